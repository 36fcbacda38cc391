# SPDX-License-Identifier: GPL-3.0-or-later
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

# libFuzzer targets (native/fuzz, scripts/fuzz.sh): every library is built
# with coverage instrumentation, ASan and UBSan so the fuzzers see into it.
option(PENCILVOX_FUZZ "Build the libFuzzer targets with ASan and UBSan (needs clang++)" OFF)
if(PENCILVOX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PENCILVOX_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g
                      -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/sanitizer_ignorelist.txt)
  # ccache does not hash the ignorelist's content (an edit would be served
  # stale objects); clang's depfiles list it, so ninja alone rebuilds right.
  set(CMAKE_CXX_COMPILER_LAUNCHER "")
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
if(PENCILVOX_BUILD_IO)
  add_subdirectory(io)
  add_subdirectory(cli)
  if(PENCILVOX_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()
if(PENCILVOX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PENCILVOX_FUZZ OR PENCILVOX_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
if(PENCILVOX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
