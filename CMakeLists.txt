cmake_minimum_required(VERSION 3.25)
project(shadebench VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SB_TESTS "Build the tests" ON)

# No -ffast-math anywhere: it assumes no NaN or Inf, which would hide exactly the
# faults the hard-case suite looks for.
# -Wshadow: a local that hides another of the same name is a bug waiting (issue 14 found
# two: raster.c `rb`, span_kernels.h `a`).
add_compile_options(-Wall -Wextra -Wshadow)
# Code layout (GATE.md, "Code layout"), for the A/B gate's sake, which compares two builds:
# - -ffile-prefix-map: __FILE__ (VK_CHECK's messages) and debug info name paths relative
#   to the source tree, so builds of one source at two paths hold the same bytes;
# - -falign-functions=64: every function starts on a cache line, so a function's own code
#   alone decides where its loops fall against 64- and 32-byte boundaries. Without it, a
#   change anywhere earlier in the link (16 bytes once) moved every hot span kernel, and
#   that moved soft phong by up to 21% on a CI machine with identical kernel code.
#   SB_FUNCTION_ALIGN=0 keeps the compiler's default (to measure what the alignment buys).
set(SB_FUNCTION_ALIGN 64 CACHE STRING "align every function to this many bytes (0: compiler default)")
add_compile_options(-ffile-prefix-map=${CMAKE_SOURCE_DIR}/=)
if(NOT SB_FUNCTION_ALIGN STREQUAL "0")
  add_compile_options(-falign-functions=${SB_FUNCTION_ALIGN})
endif()
if(SB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Issue 11: calibrated slowdowns that exist only to measure the performance gate's power
# (scripts/gate_power.py, GATE.md), e.g. -DSB_GATE_SLOWDOWN="SOFT_PHONG=12;LVP_PHONG=40".
# Empty (the default), every hook compiles to nothing (pipelines/soft/gate_slowdown.h).
# LAYOUT_PAD=N slows nothing: it puts N bytes into main.cpp's code, moving every function
# linked after it (the false-alarm scenario "layout" of gate_power.py; GATE.md, "Code layout").
set(SB_GATE_SLOWDOWN "" CACHE STRING "gate-power variant: SITE=N;... (SOFT_PHONG, SOFT_GOURAUD, SOFT_ALL, LVP_PHONG, LAYOUT_PAD)")
set(SB_GATE_GLSL_DEFS)
set(SB_GATE_LAYOUT_PAD 0)
foreach(item IN LISTS SB_GATE_SLOWDOWN)
  if(item MATCHES "^LAYOUT_PAD=([0-9]+)$")
    set(SB_GATE_LAYOUT_PAD ${CMAKE_MATCH_1})
    continue()
  endif()
  if(NOT item MATCHES "^(SOFT_PHONG|SOFT_GOURAUD|SOFT_ALL|LVP_PHONG)=[0-9]+$")
    message(FATAL_ERROR "SB_GATE_SLOWDOWN: '${item}' is not SITE=N (SOFT_PHONG, SOFT_GOURAUD, SOFT_ALL, LVP_PHONG, LAYOUT_PAD)")
  endif()
  add_compile_definitions(SB_GATE_SLOWDOWN=1 SB_GATE_SLOW_${item})
  list(APPEND SB_GATE_GLSL_DEFS -DSB_GATE_SLOW_${item})
endforeach()

find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(Vulkan REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)

find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

add_subdirectory(pipelines)              # the shared unit beside scene.h (shading.h)
add_subdirectory(pipelines/soft)
add_subdirectory(meshes)
if(EXISTS ${CMAKE_SOURCE_DIR}/spirv/CMakeLists.txt)
  add_subdirectory(spirv)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/pipelines/vulkan/CMakeLists.txt)
  add_subdirectory(pipelines/vulkan)
endif()
add_subdirectory(bench)

if(SB_TESTS)
  # The tests of a minute or more set COST (their seconds in CI): `ctest -j` starts the
  # costliest first, so that the longest (diff.lavapipe, over three minutes) does not start
  # last and run alone while the other core idles. A fresh clone has no timing history.
  enable_testing()
  add_subdirectory(tests)
endif()
