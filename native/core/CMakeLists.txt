# SPDX-License-Identifier: GPL-3.0-or-later
# The core: voxel state, drawing document and the sub-models. No OpenVDB, OIIO,
# Python or Blender here (DESIGN section 1).
add_library(pencilvox_core STATIC
  accessibility.cpp
  canvas.cpp
  composition.cpp
  document.cpp
  eraser.cpp
  fixing.cpp
  drawing.cpp
  json_reader.cpp
  large_buffer.cpp
  optics.cpp
  paper.cpp
  pencil.cpp
  preview.cpp
  paper_presets.cpp
  stroke_lanes.cpp
)
target_include_directories(pencilvox_core PUBLIC ${PROJECT_SOURCE_DIR}/native)
target_link_libraries(pencilvox_core PUBLIC TBB::tbb nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(pencilvox_core PRIVATE -Wall -Wextra)
