# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
add_executable(pencilvox_tests
  test_accessibility.cpp
  test_canvas.cpp
  test_document.cpp
  test_eraser.cpp
  test_fixing.cpp
  test_watering.cpp
  test_hard_inputs.cpp
  test_memory_estimate.cpp
  test_paper.cpp
  test_pencil.cpp
  test_preview.cpp
  test_shared_facts.cpp
  test_tools.cpp
)
target_link_libraries(pencilvox_tests PRIVATE pencilvox_core GTest::gtest_main)
target_compile_definitions(pencilvox_tests PRIVATE PENCILVOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(pencilvox_tests DISCOVERY_TIMEOUT 60)

if(TARGET pencilvox_io)
  add_executable(pencilvox_io_tests test_canvas_file.cpp test_image_file.cpp)
  target_link_libraries(pencilvox_io_tests PRIVATE pencilvox_io GTest::gtest_main)
  target_compile_definitions(pencilvox_io_tests PRIVATE PENCILVOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(pencilvox_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/native)
  gtest_discover_tests(pencilvox_io_tests DISCOVERY_TIMEOUT 60)
endif()

# The core's layering on its #include lines: nothing from io/, cli/,
# python/, OpenVDB, OIIO or pybind11, and JSON in the document layer only
# (native/tests/layering). It reads sources, so it needs no module.
add_test(NAME core_layering
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/layering)
