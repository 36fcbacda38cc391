# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
add_executable(pencilvox
  main.cpp
  cmd_draw.cpp
  cmd_info.cpp
  cmd_oda.cpp
  cmd_paper.cpp
  cmd_preview.cpp
  cmd_render.cpp
  progress_bar.cpp
)
target_link_libraries(pencilvox PRIVATE pencilvox_io CLI11::CLI11)
target_compile_options(pencilvox PRIVATE -Wall -Wextra)
# `render` finds the add-on's batch script in the source tree unless
# PENCILVOX_BATCH_SCRIPT says otherwise.
target_compile_definitions(pencilvox PRIVATE PENCILVOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
