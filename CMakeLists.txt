# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(amphibox VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(AMPH_SANITIZE "Build every target with AddressSanitizer and UBSan" OFF)
option(AMPH_TSAN "Build every target with ThreadSanitizer (the tsan preset: live mode, clips, sweeps)" OFF)
if(AMPH_SANITIZE AND AMPH_TSAN)
  message(FATAL_ERROR "AMPH_SANITIZE and AMPH_TSAN cannot be on together (ASan and TSan exclude each other)")
endif()
if(AMPH_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
option(AMPHIBOX_RENDER "Build the offscreen renderer (EGL, OpenGL ES, FreeType, libpng, FFmpeg): stills and clips" ON)
if(AMPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
set(AMPH_WARNINGS -Wall -Wextra -Wshadow -Wpointer-arith -Wformat=2 -Wno-unused-parameter)

find_package(box2d 2.4 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(READLINE REQUIRED IMPORTED_TARGET readline)

# The layers, each a library that only uses the ones before it:
#   amph_physics (Box2D only) <- amph_io <- amph_console (no GL, no libav)
#   <- amph_render, amph_film (EGL, GLES, FreeType, libpng, libav*) <- amphibox

# ---------------------------------------------------------------- physics
# Public headers in physics/include/amphibox; the Box2D bridge and the sim's
# internals are private to the library (and to its tests).
set(AMPH_PHYSICS_SOURCES
  physics/src/amph_clock.c
  physics/src/amph_params.c
  physics/src/amph_compile.c
  physics/src/amph_robot.c
  physics/src/amph_modes.c
  physics/src/amph_sim.c
  physics/src/amph_chain.c
  physics/src/amph_metrics.c
  physics/src/amph_channels.c
  physics/src/amph_scene.c
  physics/src/amph_units.c
  physics/src/amph_sweep.c
  physics/water/amph_hydro_paper.c
  physics/water/amph_hydro_geometric.c
  physics/water/amph_hydro_shallow.c
  physics/water/amph_hydro_radiation.c
  physics/world/amph_terrain.c
  physics/world/amph_ground.c
  physics/world/amph_outline.c
  physics/bridge/amph_bridge.cpp
)
# compiled once, position-independent: the static library and the shared one
# (for the Python package) are made of the same objects
add_library(amph_physics_objects OBJECT ${AMPH_PHYSICS_SOURCES})
set_target_properties(amph_physics_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(amph_physics_objects
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/physics/include/amphibox>
  PRIVATE physics/src physics/bridge)
# only what the public headers mark AMPH_API is exported (a shared build)
target_compile_options(amph_physics_objects PRIVATE ${AMPH_WARNINGS} -fvisibility=hidden)
target_compile_definitions(amph_physics_objects PRIVATE AMPH_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(amph_physics_objects PRIVATE box2d::box2d)

add_library(amph_physics STATIC $<TARGET_OBJECTS:amph_physics_objects>)
target_include_directories(amph_physics
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/physics/include/amphibox>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/amphibox>)
target_link_libraries(amph_physics PRIVATE box2d::box2d PUBLIC Threads::Threads m)

# libamph_physics.so: the same library, shared (its API the AMPH_API declarations)
add_library(amph_physics_shared SHARED $<TARGET_OBJECTS:amph_physics_objects>)
set_target_properties(amph_physics_shared PROPERTIES OUTPUT_NAME amph_physics VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(amph_physics_shared
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/physics/include/amphibox>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/amphibox>)
target_link_libraries(amph_physics_shared PRIVATE box2d::box2d PUBLIC Threads::Threads m)
# what the physics library's own tests and benchmarks may include
add_library(amph_physics_private INTERFACE)
target_include_directories(amph_physics_private INTERFACE physics/src physics/bridge)

# ---------------------------------------------------------------- io
# Where output bytes go: atomic files, standard output; CSV files and
# provenance lines, read and written in one place.
add_library(amph_io STATIC sandbox/io/file_sink.c sandbox/io/csv.c)
target_include_directories(amph_io PUBLIC sandbox/io)
target_compile_options(amph_io PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_io PUBLIC amph_physics)

# ---------------------------------------------------------------- console
# The console, its core commands, sweeps and the view settings: no GL, no libav.
add_library(amph_console STATIC
  sandbox/console/lexer.c
  sandbox/console/view.c
  sandbox/console/console.c
  sandbox/console/commands.c
  sandbox/console/sweep.c
  sandbox/console/sweep_cmd.c
  sandbox/console/trace_cmd.c
)
target_include_directories(amph_console PUBLIC sandbox/console)
target_compile_options(amph_console PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_console PUBLIC amph_physics amph_io Threads::Threads)

# ---------------------------------------------------------------- plots
# Charts of sweep and trace CSVs drawn by PLplot (cairo: PNG, SVG); no GL.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(amph_plots STATIC
  sandbox/plots/chart.c
  sandbox/plots/chart_plplot.c
  sandbox/plots/heatmap.c
  sandbox/plots/plot_cmd.c
)
target_include_directories(amph_plots PUBLIC sandbox/plots)
target_compile_options(amph_plots PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_plots PUBLIC amph_console amph_io PRIVATE PkgConfig::PLPLOT ZLIB::ZLIB m)

# ---------------------------------------------------------------- studies
# Optimisation and calibration with NLopt (BOBYQA); no GL.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
add_library(amph_studies STATIC sandbox/studies/study_cmd.c)
target_include_directories(amph_studies PUBLIC sandbox/studies)
target_compile_options(amph_studies PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_studies PUBLIC amph_console amph_io PRIVATE PkgConfig::NLOPT m)

# ---------------------------------------------------------------- renderer
# Offscreen EGL + OpenGL ES 3.0 renderer, FreeType text, PNG and MP4 writers,
# and the film (the console module that draws and records the world). The
# shaders in assets/shaders/ are embedded into a generated C file, so the
# program draws from any working folder.
if(AMPHIBOX_RENDER)
  pkg_check_modules(AMPH_RENDER_DEPS REQUIRED IMPORTED_TARGET egl glesv2 freetype2 libpng)
  # FFmpeg's libraries: their headers at build time, the libraries loaded
  # by video_mp4.c when the first clip is opened (dlopen, by the sonames
  # below: libavformat 59.x is libavformat.so.59), so that a program that
  # films nothing does not pay for loading them at every start
  pkg_check_modules(AMPH_AV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
  foreach(lib avformat avcodec avutil swscale)
    string(REGEX MATCH "^[0-9]+" major "${AMPH_AV_lib${lib}_VERSION}")
    string(TOUPPER ${lib} LIB)
    list(APPEND AMPH_AV_SONAMES "AMPH_SO_${LIB}=\"lib${lib}.so.${major}\"")
  endforeach()
  set(AMPH_SHADER_DIR ${PROJECT_SOURCE_DIR}/assets/shaders)
  file(GLOB AMPH_SHADER_FILES CONFIGURE_DEPENDS ${AMPH_SHADER_DIR}/*.vert ${AMPH_SHADER_DIR}/*.frag)
  list(SORT AMPH_SHADER_FILES)
  set(AMPH_SHADERS_C ${PROJECT_BINARY_DIR}/generated/amph_shaders.c)
  add_custom_command(OUTPUT ${AMPH_SHADERS_C}
    COMMAND ${CMAKE_COMMAND} -DOUT=${AMPH_SHADERS_C} -DDIR=${AMPH_SHADER_DIR}
            -P ${AMPH_SHADER_DIR}/embed_shaders.cmake
    DEPENDS ${AMPH_SHADER_FILES} ${AMPH_SHADER_DIR}/embed_shaders.cmake
    COMMENT "Embedding shaders from assets/shaders"
    VERBATIM)
  add_library(amph_render STATIC
    sandbox/render/render_egl.c
    sandbox/render/render_text.c
    sandbox/render/render_draw.c
    sandbox/render/png_write.c
    sandbox/render/video_mp4.c
    sandbox/render/yuv420.c
    sandbox/render/recorder.c
    ${AMPH_SHADERS_C}
  )
  target_include_directories(amph_render PUBLIC sandbox/render)
  # the colour conversion's row loops vectorise at -O3 (see yuv420.c)
  set_source_files_properties(sandbox/render/yuv420.c PROPERTIES COMPILE_OPTIONS "-O3")
  target_compile_options(amph_render PRIVATE ${AMPH_WARNINGS})
  target_link_libraries(amph_render PUBLIC amph_physics amph_io PkgConfig::AMPH_RENDER_DEPS Threads::Threads m
    PRIVATE ${CMAKE_DL_LIBS})
  target_include_directories(amph_render PRIVATE ${AMPH_AV_INCLUDE_DIRS})
  set_source_files_properties(sandbox/render/video_mp4.c PROPERTIES COMPILE_DEFINITIONS "${AMPH_AV_SONAMES}")

  add_library(amph_film STATIC sandbox/render/film.c sandbox/render/film_commands.c sandbox/render/montage.c)
  target_compile_options(amph_film PRIVATE ${AMPH_WARNINGS})
  target_link_libraries(amph_film PUBLIC amph_render amph_console)

  # ---------------------------------------------------------------- live mode
  # The world in real time on its own thread, and a web page that shows and
  # steers it: libmicrohttpd serves it, libturbojpeg compresses the frames.
  # The page (assets/live/index.html) is embedded like the shaders.
  pkg_check_modules(AMPH_LIVE_DEPS REQUIRED IMPORTED_TARGET libmicrohttpd libturbojpeg)
  set(AMPH_LIVE_PAGE ${PROJECT_SOURCE_DIR}/assets/live/index.html)
  set(AMPH_LIVE_PAGE_C ${PROJECT_BINARY_DIR}/generated/amph_live_page.c)
  add_custom_command(OUTPUT ${AMPH_LIVE_PAGE_C}
    COMMAND ${CMAKE_COMMAND} -DIN=${AMPH_LIVE_PAGE} -DOUT=${AMPH_LIVE_PAGE_C}
            -P ${PROJECT_SOURCE_DIR}/assets/live/embed_page.cmake
    DEPENDS ${AMPH_LIVE_PAGE} ${PROJECT_SOURCE_DIR}/assets/live/embed_page.cmake
    COMMENT "Embedding the live page from assets/live"
    VERBATIM)
  add_library(amph_live STATIC
    sandbox/live/live.c sandbox/live/live_frames.c sandbox/live/live_http.c sandbox/live/live_text.c
    ${AMPH_LIVE_PAGE_C})
  target_include_directories(amph_live PUBLIC sandbox/live)
  target_compile_options(amph_live PRIVATE ${AMPH_WARNINGS})
  target_link_libraries(amph_live PUBLIC amph_film PRIVATE PkgConfig::AMPH_LIVE_DEPS Threads::Threads m)
endif()

# ---------------------------------------------------------------- program
# The modules of this build (the film, or commands saying there is none), and
# the program: main and the REPL.
if(AMPHIBOX_RENDER)
  add_library(amph_app STATIC sandbox/app/app.c sandbox/app/rerun.c sandbox/app/with_render.c)
  target_link_libraries(amph_app PUBLIC amph_console amph_plots amph_studies amph_film amph_live)
else()
  add_library(amph_app STATIC sandbox/app/app.c sandbox/app/rerun.c sandbox/app/no_render.c)
  target_link_libraries(amph_app PUBLIC amph_console amph_plots amph_studies)
endif()
target_include_directories(amph_app PUBLIC sandbox/app)
target_compile_options(amph_app PRIVATE ${AMPH_WARNINGS})

add_executable(amphibox sandbox/app/main.c sandbox/app/repl.c sandbox/app/manpage.c)
target_compile_options(amphibox PRIVATE ${AMPH_WARNINGS})
# the man page names where the scripts are installed
target_compile_definitions(amphibox PRIVATE
  AMPH_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/amphibox")
target_link_libraries(amphibox PRIVATE amph_app PkgConfig::READLINE)

# ---------------------------------------------------------------- man page
# amphibox(1), written by the program itself (`amphibox --man`) from its
# command and parameter tables, so that it lists what this build has.
set(AMPH_MAN ${PROJECT_BINARY_DIR}/amphibox.1)
set(AMPH_MAN_SCRIPT ${PROJECT_BINARY_DIR}/generated/write_man.cmake)
file(WRITE ${AMPH_MAN_SCRIPT} [=[
execute_process(COMMAND "${EXE}" --man OUTPUT_FILE "${OUT}.tmp" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE "${OUT}.tmp")
  message(FATAL_ERROR "${EXE} --man failed (${rc})")
endif()
file(RENAME "${OUT}.tmp" "${OUT}")
]=])
add_custom_command(OUTPUT ${AMPH_MAN}
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:amphibox> -DOUT=${AMPH_MAN} -P ${AMPH_MAN_SCRIPT}
  DEPENDS amphibox ${AMPH_MAN_SCRIPT}
  COMMENT "Writing the man page amphibox.1 (amphibox --man)"
  VERBATIM)
add_custom_target(amphibox_man ALL DEPENDS ${AMPH_MAN})

# ---------------------------------------------------------------- install
# The program, its scripts and man page; the physics library (static) with
# its public headers, a pkg-config file and a CMake package (amphibox::physics),
# the same library shared (amphibox::physics_shared, libamph_physics.so) and the Python package.
include(CMakePackageConfigHelpers)
install(TARGETS amphibox RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY assets/scripts assets/lessons assets/feet DESTINATION ${CMAKE_INSTALL_DATADIR}/amphibox)
install(FILES ${AMPH_MAN} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

set_target_properties(amph_physics PROPERTIES EXPORT_NAME physics)
set_target_properties(amph_physics_shared PROPERTIES EXPORT_NAME physics_shared)
install(TARGETS amph_physics amph_physics_shared EXPORT amphiboxTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY physics/include/amphibox DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")

set(AMPH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/amphibox)
install(EXPORT amphiboxTargets NAMESPACE amphibox:: DESTINATION ${AMPH_CMAKE_DIR})
configure_package_config_file(physics/amphiboxConfig.cmake.in
  ${PROJECT_BINARY_DIR}/amphiboxConfig.cmake INSTALL_DESTINATION ${AMPH_CMAKE_DIR})
# 0.x: a minor version may break the API
write_basic_package_version_file(${PROJECT_BINARY_DIR}/amphiboxConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/amphiboxConfig.cmake ${PROJECT_BINARY_DIR}/amphiboxConfigVersion.cmake
  DESTINATION ${AMPH_CMAKE_DIR})

# pkg-config: relocatable (the prefix found from the file's own folder)
set(AMPH_PC_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${AMPH_PC_DIR}")
  set(AMPH_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH AMPH_PC_TO_PREFIX /p/${AMPH_PC_DIR} /p)
  string(REGEX REPLACE "/$" "" AMPH_PC_TO_PREFIX "${AMPH_PC_TO_PREFIX}")
  set(AMPH_PC_PREFIX "\${pcfiledir}/${AMPH_PC_TO_PREFIX}")
endif()
foreach(dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(AMPH_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(AMPH_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()
configure_file(physics/amphibox.pc.in ${PROJECT_BINARY_DIR}/amphibox.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/amphibox.pc DESTINATION ${AMPH_PC_DIR})

# ---------------------------------------------------------------- python
# The Python package `amphibox` (physics/python): a cffi extension over
# libamph_physics.so, importable from the build tree with
# PYTHONPATH=<build>/python and installed into the Python site folder.
# Not with the sanitizers: the interpreter is not instrumented.
option(AMPHIBOX_PYTHON "Build the Python package amphibox (cffi, numpy) over libamph_physics.so" ON)
set(AMPH_BUILD_PYTHON OFF)
if(AMPHIBOX_PYTHON AND (AMPH_SANITIZE OR AMPH_TSAN))
  message(STATUS "amphibox: the Python package is left out of a sanitizer build")
elseif(AMPHIBOX_PYTHON)
  # Debian's interpreter, where apt puts python3-cffi and python3-numpy
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import cffi, numpy" RESULT_VARIABLE AMPH_PY_RC
    OUTPUT_QUIET ERROR_QUIET)
  if(AMPH_PY_RC)
    message(FATAL_ERROR "amphibox: ${Python3_EXECUTABLE} cannot import cffi and numpy: run `sh .ci/setup.sh` "
      "(python3-cffi, python3-numpy) or configure with -DAMPHIBOX_PYTHON=OFF")
  endif()
  set(AMPH_BUILD_PYTHON ON)
  set(AMPH_PY_OUT ${PROJECT_BINARY_DIR}/python/amphibox)
  set(AMPH_PY_C ${PROJECT_BINARY_DIR}/python/_amphibox.c)
  add_custom_command(OUTPUT ${AMPH_PY_C}
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/physics/python/build_ffi.py
            ${PROJECT_SOURCE_DIR}/physics/python/amphibox_py.h ${AMPH_PY_C}
    DEPENDS physics/python/build_ffi.py physics/python/amphibox_py.h
    COMMENT "Writing the cffi source of amphibox._amphibox"
    VERBATIM)
  Python3_add_library(amph_python MODULE WITH_SOABI ${AMPH_PY_C} physics/python/amphibox_py.c)
  set_source_files_properties(physics/python/amphibox_py.c PROPERTIES COMPILE_OPTIONS "${AMPH_WARNINGS}")
  target_include_directories(amph_python PRIVATE physics/python)
  target_link_libraries(amph_python PRIVATE amph_physics_shared)
  set(AMPH_PYTHON_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "where `cmake --install` puts the Python package, under the prefix")
  file(RELATIVE_PATH AMPH_PY_TO_LIB "/p/${AMPH_PYTHON_DIR}/amphibox" "/p/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(amph_python PROPERTIES OUTPUT_NAME _amphibox LIBRARY_OUTPUT_DIRECTORY ${AMPH_PY_OUT}
    BUILD_RPATH "$<TARGET_FILE_DIR:amph_physics_shared>" INSTALL_RPATH "$ORIGIN/${AMPH_PY_TO_LIB}")
  configure_file(physics/python/amphibox/__init__.py ${AMPH_PY_OUT}/__init__.py COPYONLY)
  install(TARGETS amph_python LIBRARY DESTINATION ${AMPH_PYTHON_DIR}/amphibox)
  install(FILES physics/python/amphibox/__init__.py DESTINATION ${AMPH_PYTHON_DIR}/amphibox)
endif()

# ---------------------------------------------------------------- tests
enable_testing()
add_subdirectory(tests)
