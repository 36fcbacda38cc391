# SPDX-License-Identifier: GPL-3.0-or-later
# Fuzz targets (docs/TESTING.md). With PENCILVOX_FUZZ (clang) they are
# libFuzzer binaries built with ASan and UBSan (scripts/fuzz.sh); otherwise
# each target is linked to a small driver that replays the seed corpus and
# the inputs that once crashed, as a ctest test of every build.
set(PENCILVOX_FUZZ_TARGETS fuzz_document)
if(TARGET pencilvox_io)
  list(APPEND PENCILVOX_FUZZ_TARGETS fuzz_vdb_reader)
endif()
set(PENCILVOX_FUZZ_CORPUS_fuzz_document document)
set(PENCILVOX_FUZZ_CORPUS_fuzz_vdb_reader vdb)

foreach(target IN LISTS PENCILVOX_FUZZ_TARGETS)
  set(corpus ${PENCILVOX_FUZZ_CORPUS_${target}})
  if(PENCILVOX_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(replay ${target})
  else()
    add_executable(${target}_replay ${target}.cpp replay_main.cpp)
    set(replay ${target}_replay)
  endif()
  if(target STREQUAL "fuzz_vdb_reader")
    target_link_libraries(${replay} PRIVATE pencilvox_io)
    if(PENCILVOX_FUZZ)
      target_sources(${replay} PRIVATE bounded_new.cpp)  # huge `new` throws, as without ASan
    endif()
  else()
    target_link_libraries(${replay} PRIVATE pencilvox_core)
  endif()
  target_compile_options(${replay} PRIVATE -Wall -Wextra)
  if(PENCILVOX_FUZZ)
    set(replay_flags -runs=0)  # libFuzzer: load (run) the corpus folders once, no mutations
  else()
    set(replay_flags)
  endif()
  if(PENCILVOX_BUILD_TESTS OR PENCILVOX_FUZZ)
    add_test(NAME ${target}_replay
      COMMAND ${replay} ${replay_flags} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${corpus})
    # Under ASan: OpenVDB's own leaks on damaged trees are known (the file says).
    set_tests_properties(${target}_replay PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_suppressions.txt:print_suppressions=0")
  endif()
endforeach()
