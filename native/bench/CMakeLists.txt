# SPDX-License-Identifier: GPL-3.0-or-later
find_package(benchmark REQUIRED)
add_executable(pencilvox_bench bench_paper.cpp)
target_link_libraries(pencilvox_bench PRIVATE pencilvox_core benchmark::benchmark)
target_include_directories(pencilvox_bench PRIVATE ${PROJECT_SOURCE_DIR}/native)
if(TARGET pencilvox_io)
  add_executable(pencilvox_bench_io bench_export.cpp)
  target_link_libraries(pencilvox_bench_io PRIVATE pencilvox_io benchmark::benchmark)
endif()
