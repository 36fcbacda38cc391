# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
add_executable(pencilvox
  main.cpp
  memory_guard.cpp
  cmd_draw.cpp
  cmd_info.cpp
  cmd_oda.cpp
  cmd_paper.cpp
  cmd_preview.cpp
  cmd_render.cpp
  progress_bar.cpp
  table_options.cpp
)
target_link_libraries(pencilvox PRIVATE pencilvox_io CLI11::CLI11)
target_compile_options(pencilvox PRIVATE -Wall -Wextra)

# `render` runs the add-on's batch script from where an installed Pencilvox
# keeps it, <prefix>/share/pencilvox/addon/pencilvox (or from
# $PENCILVOX_BATCH_SCRIPT). The build tree stages the add-on in the same place
# relative to this executable (native/share/... beside native/cli/), so the
# CLI in the build tree and an installed one find it alike.
set(PENCILVOX_STAGED_ADDON ${CMAKE_CURRENT_BINARY_DIR}/../share/pencilvox/addon/pencilvox)
file(GLOB_RECURSE PENCILVOX_ADDON_PY CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/addon/pencilvox/*.py)
file(GLOB PENCILVOX_DATA_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/*.json)
add_custom_command(
  OUTPUT ${PENCILVOX_STAGED_ADDON}/batch_render.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${PENCILVOX_STAGED_ADDON}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/addon/pencilvox ${PENCILVOX_STAGED_ADDON}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${PENCILVOX_STAGED_ADDON}/__pycache__
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PENCILVOX_STAGED_ADDON}/data
  COMMAND ${CMAKE_COMMAND} -E copy ${PENCILVOX_DATA_FILES} ${PENCILVOX_STAGED_ADDON}/data/
  DEPENDS ${PENCILVOX_ADDON_PY} ${PENCILVOX_DATA_FILES}
  COMMENT "Staging the add-on's batch entry point beside the CLI")
add_custom_target(pencilvox_batch_script ALL DEPENDS ${PENCILVOX_STAGED_ADDON}/batch_render.py)
add_dependencies(pencilvox pencilvox_batch_script)

install(TARGETS pencilvox RUNTIME DESTINATION bin COMPONENT cli)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/addon/pencilvox/ DESTINATION share/pencilvox/addon/pencilvox COMPONENT cli
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(FILES ${PENCILVOX_DATA_FILES} DESTINATION share/pencilvox/addon/pencilvox/data COMPONENT cli)
