# SPDX-License-Identifier: MIT
# One runner per group, taking a name filter; each suite is its own ctest test.

# ---- physics and console tests (every build)
add_executable(amph_tests
  runner.c
  test_hydro.c
  test_radiation.c
  test_model.c
  test_modes.c
  test_sim.c
  test_takeover.c
  test_ground.c
  test_terrain.c
  test_outline.c
  test_determinism.c
  test_chain.c
  test_metrics.c
  test_oscillation.c
  test_reference.c
  ref_integrator.c
  test_paper.c
  test_console.c
  test_readme.c
  test_interrupt.c
  test_outputs.c
  test_trace.c
  test_plot.c
  test_study.c
  test_csv.c
)
target_compile_options(amph_tests PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_tests PRIVATE amph_app amph_physics_private)
target_compile_definitions(amph_tests PRIVATE
  AMPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AMPH_BINARY="$<TARGET_FILE:amphibox>"
  AMPH_HAS_RENDER=$<BOOL:${AMPHIBOX_RENDER}>)
add_dependencies(amph_tests amphibox)

foreach(suite hydro radiation model modes sim terrain determinism chain outline metrics oscillation reference paper console interrupt
        progress outputs trace study csv rerun)
  add_test(NAME ${suite} COMMAND amph_tests ${suite}.)
endforeach()
# The costly suites cut into entries that `ctest -j2` can run side by side:
# each named case its own entry, and the suite's last entry everything the
# others leave ("-NAME": amph_tests leaves out the tests whose name holds it),
# so that no case is lost.
add_test(NAME ground_40 COMMAND amph_tests ground.speed_converges_at_40)
add_test(NAME ground_43 COMMAND amph_tests ground.speed_converges_at_43)
add_test(NAME ground_60 COMMAND amph_tests ground.speed_converges_at_60)
add_test(NAME ground COMMAND amph_tests ground. -ground.speed_converges_at_)
add_test(NAME plot_lesson_6 COMMAND amph_tests plot.lesson_6)
add_test(NAME plot COMMAND amph_tests plot. -plot.lesson_6)
add_test(NAME docs_guide COMMAND amph_tests docs.guide_examples)
add_test(NAME docs COMMAND amph_tests docs. -docs.guide_examples)
# The console's tests run the program, which may open EGL: one-time leaks
# inside Mesa/LLVM are suppressed, the project's own are not.
set_tests_properties(console docs docs_guide outputs plot plot_lesson_6 rerun PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
set_tests_properties(paper reference docs docs_guide ground ground_40 ground_43 ground_60 PROPERTIES TIMEOUT 900)

# Tiers, as ctest labels: `fast` (every module's quick suites, and a quick
# case of each slow one: ctest --preset fast), `slow` (the physics references,
# outputs, charts, studies), `docs` (the README's and the guide's examples
# and figures), `ground` (the walking ensembles and the crossings; the three
# ensembles also `ensemble`, which the asan preset leaves out), `live` and
# `install` (set where those tests are made).
set_tests_properties(hydro radiation model modes sim terrain outline determinism chain metrics oscillation paper console
  interrupt progress trace csv rerun PROPERTIES LABELS fast)
set_tests_properties(reference outputs plot plot_lesson_6 study PROPERTIES LABELS slow)
set_tests_properties(docs docs_guide PROPERTIES LABELS docs)
set_tests_properties(ground PROPERTIES LABELS ground)
set_tests_properties(ground_40 ground_43 ground_60 PROPERTIES LABELS "ground;ensemble")
# the quick cases of the slow suites, so that the fast tier reaches every module
add_test(NAME plot_quick COMMAND amph_tests plot.bad_columns_and_files)
add_test(NAME study_quick COMMAND amph_tests study.fit_refuses_rows_with_extra_or_missing_fields)
add_test(NAME outputs_quick COMMAND amph_tests outputs.read_only_file_is_not_replaced)
set_tests_properties(plot_quick study_quick outputs_quick PROPERTIES LABELS fast
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

# ---- install: this build into a temporary prefix, then a C program built
# against it with pkg-config and with find_package(amphibox) (install_test.sh)
add_test(NAME install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER}
  "$<$<BOOL:${AMPH_SANITIZE}>:-fsanitize=address,undefined>")
set_tests_properties(install PROPERTIES LABELS install TIMEOUT 600)

# ---- Python: the package against the program (pytest), from the build tree
if(AMPH_BUILD_PYTHON)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES LABELS "fast;python" TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AMPHIBOX=$<TARGET_FILE:amphibox>;PYTHON=${Python3_EXECUTABLE};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()

# ---- Slurm: a sweep as a job array on a single-node Slurm started by the
# test (slurm_test.sh), merged and compared with the unsharded sweep
add_test(NAME slurm COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:amphibox> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES LABELS "install;slurm" TIMEOUT 300
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")

# ---- benchmark (run by hand)
add_executable(amph_bench bench.c ref_integrator.c)
target_compile_options(amph_bench PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_bench PRIVATE amph_console amph_physics_private)
# beside Chipmunk2D, when Debian's libchipmunk-dev is installed (.ci/setup.sh installs it)
find_path(AMPH_CHIPMUNK_INCLUDE chipmunk/chipmunk.h)
find_library(AMPH_CHIPMUNK_LIB chipmunk)
if(AMPH_CHIPMUNK_INCLUDE AND AMPH_CHIPMUNK_LIB)
  add_executable(amph_bench_chipmunk bench_chipmunk.c)
  target_compile_options(amph_bench_chipmunk PRIVATE ${AMPH_WARNINGS})
  target_include_directories(amph_bench_chipmunk PRIVATE ${AMPH_CHIPMUNK_INCLUDE})
  target_link_libraries(amph_bench_chipmunk PRIVATE amph_console amph_physics_private ${AMPH_CHIPMUNK_LIB} m)
endif()
add_executable(amph_bench_memory bench_memory.c)
target_compile_options(amph_bench_memory PRIVATE ${AMPH_WARNINGS})
target_compile_definitions(amph_bench_memory PRIVATE AMPHIBOX_EXE="$<TARGET_FILE:amphibox>")
add_dependencies(amph_bench_memory amphibox)

# ---- console fuzzer (sandbox: console fuzz block) --------------------------
# libFuzzer target for the console; needs clang. Build it in its own tree:
#   CC=clang CXX=clang++ cmake -B build-fuzz -DAMPH_FUZZ=ON -DAMPH_SANITIZE=ON
#   cmake --build build-fuzz --target amph_fuzz_console
option(AMPH_FUZZ "Build the libFuzzer console target (clang only)" OFF)
if(AMPH_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES Clang)
    message(FATAL_ERROR "AMPH_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  # coverage feedback from the console library itself, the output files
  # (amph_io: the harness lets commands write) and the film's commands
  target_compile_options(amph_console PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(amph_io PRIVATE -fsanitize=fuzzer-no-link)
  if(AMPHIBOX_RENDER)
    target_compile_options(amph_film PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  add_executable(amph_fuzz_console fuzz_console.c)
  target_compile_options(amph_fuzz_console PRIVATE ${AMPH_WARNINGS} -fsanitize=fuzzer)
  target_link_options(amph_fuzz_console PRIVATE -fsanitize=fuzzer)
  target_link_libraries(amph_fuzz_console PRIVATE amph_app)
endif()
# ---- end of the console fuzz block ------------------------------------------

# ---- renderer and film tests and benchmark (builds with the renderer) -------
if(AMPHIBOX_RENDER)
  add_executable(amph_render_tests runner.c test_render.c test_film.c)
  target_compile_options(amph_render_tests PRIVATE ${AMPH_WARNINGS})
  # (the tests read clips back with libavformat themselves)
  target_link_libraries(amph_render_tests PRIVATE amph_film PkgConfig::AMPH_AV)
  add_test(NAME render COMMAND amph_render_tests render.)
  add_test(NAME film COMMAND amph_render_tests film.)
  # One-time leaks inside Mesa/LLVM and x264 are suppressed; the project's own are not.
  set_tests_properties(render film PROPERTIES TIMEOUT 300 LABELS fast
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

  # live mode in process: the server, its refusals, the replayed log
  add_executable(amph_live_tests runner.c test_live.c)
  target_compile_options(amph_live_tests PRIVATE ${AMPH_WARNINGS})
  target_link_libraries(amph_live_tests PRIVATE amph_app)
  target_compile_definitions(amph_live_tests PRIVATE AMPH_BINARY="$<TARGET_FILE:amphibox>")
  # (the two floods of slow commands in an entry of their own, beside the fast tier)
  add_test(NAME live COMMAND amph_live_tests live. -live.a_f)
  add_test(NAME live_queue COMMAND amph_live_tests live.a_f)
  set_tests_properties(live PROPERTIES TIMEOUT 300 LABELS "fast;live"
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  set_tests_properties(live_queue PROPERTIES TIMEOUT 300 LABELS "slow;live"
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

  # live mode through headless Chromium (Selenium): Debian's own python3,
  # which has python3-selenium; skipped (77) where no browser is installed
  find_program(AMPH_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(AMPH_SYSTEM_PYTHON3)
    add_test(NAME live_browser COMMAND ${AMPH_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/live_browser_test.py
      $<TARGET_FILE:amphibox> ${PROJECT_BINARY_DIR}/live_page.png)
    set_tests_properties(live_browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS live
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endif()

  add_executable(amph_bench_render bench_render.c)
  target_compile_options(amph_bench_render PRIVATE ${AMPH_WARNINGS})
  target_link_libraries(amph_bench_render PRIVATE amph_film PkgConfig::AMPH_AV)
endif()
# ---- end of the renderer block ----------------------------------------------
