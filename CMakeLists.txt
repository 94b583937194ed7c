# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(amphibox VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(AMPH_SANITIZE "Build every target with AddressSanitizer and UBSan" OFF)
if(AMPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
set(AMPH_WARNINGS -Wall -Wextra -Wshadow -Wpointer-arith -Wformat=2 -Wno-unused-parameter)

find_package(box2d 2.4 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(READLINE REQUIRED IMPORTED_TARGET readline)

# ---------------------------------------------------------------- physics
add_library(amph_physics STATIC
  physics/amph_params.c
  physics/amph_robot.c
  physics/amph_hydro.c
  physics/amph_modes.c
  physics/amph_sim.c
  physics/amph_metrics.c
  physics/amph_scene.c
  physics/amph_bridge.cpp
)
target_include_directories(amph_physics PUBLIC physics)
target_compile_options(amph_physics PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_physics PRIVATE box2d::box2d PUBLIC m)

# ---------------------------------------------------------------- sandbox
# The console, experiments and the program. (sandbox: console block)
add_library(amph_console STATIC
  sandbox/units.c
  sandbox/lexer.c
  sandbox/console.c
  sandbox/commands.c
  sandbox/sweep.c
  sandbox/film.c
)
target_include_directories(amph_console PUBLIC sandbox)
target_compile_options(amph_console PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_console PUBLIC amph_physics amph_render Threads::Threads)

add_executable(amphibox sandbox/main.c sandbox/repl.c)
target_compile_options(amphibox PRIVATE ${AMPH_WARNINGS})
target_compile_definitions(amphibox PRIVATE AMPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(amphibox PRIVATE amph_console PkgConfig::READLINE)

# ---------------------------------------------------------------- renderer
# Offscreen EGL + OpenGL ES 3.0 renderer, FreeType text, PNG and MP4 writers
# (sandbox: renderer block). The shaders in assets/shaders/ are embedded into
# a generated C file, so the program draws from any working folder.
pkg_check_modules(AMPH_RENDER_DEPS REQUIRED IMPORTED_TARGET
  egl glesv2 freetype2 libpng libavformat libavcodec libavutil libswscale)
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
  sandbox/render_egl.c
  sandbox/render_text.c
  sandbox/render_draw.c
  sandbox/file_sink.c
  sandbox/png_write.c
  sandbox/video_mp4.c
  sandbox/recorder.c
  ${AMPH_SHADERS_C}
)
target_include_directories(amph_render PUBLIC sandbox)
target_compile_options(amph_render PRIVATE ${AMPH_WARNINGS})
target_link_libraries(amph_render PUBLIC amph_physics PkgConfig::AMPH_RENDER_DEPS Threads::Threads m)
# ---------------------------------------------------------------- end of the renderer block

# ---------------------------------------------------------------- tests
enable_testing()
add_subdirectory(tests)
