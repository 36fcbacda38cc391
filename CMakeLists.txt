# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(pencilvox VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(PENCILVOX_BUILD_TESTS "Build the GoogleTest tests" ON)
option(PENCILVOX_BUILD_BENCH "Build the Google Benchmark benchmarks" ON)
option(PENCILVOX_BUILD_PYTHON "Build the _pencilvox Python module" ON)
option(PENCILVOX_BUILD_IO "Build the OpenVDB/OIIO layer, the CLI and the module" ON)
option(PENCILVOX_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

if(PENCILVOX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(native)
add_subdirectory(addon)
