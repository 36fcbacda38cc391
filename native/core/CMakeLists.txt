# SPDX-License-Identifier: GPL-3.0-or-later
# The core: voxel state, drawing document and the sub-models. No OpenVDB, OIIO,
# Python or Blender here (DESIGN section 1).
# ctest core_layering checks it on the #include lines, and that no sub-model
# header includes JSON (only the document layer: document, drawing, tools,
# tool_parsers).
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
  paper_looks.cpp
  pencil.cpp
  preview.cpp
  paper_presets.cpp
  stroke_lanes.cpp
  tool_parsers.cpp
  tools.cpp
  watering.cpp
)
target_include_directories(pencilvox_core PUBLIC ${PROJECT_SOURCE_DIR}/native)
target_link_libraries(pencilvox_core PUBLIC TBB::tbb nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(pencilvox_core PRIVATE -Wall -Wextra)

# The paper looks: one JSON file shared with the add-on (core/transfer.py),
# compiled in as a string (core/paper_looks.h).
set(PENCILVOX_PAPER_LOOKS ${PROJECT_SOURCE_DIR}/addon/pencilvox/core/paper_looks.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PENCILVOX_PAPER_LOOKS})
file(READ ${PENCILVOX_PAPER_LOOKS} PENCILVOX_PAPER_LOOKS_JSON)
configure_file(paper_looks_json.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/generated/paper_looks_json.h @ONLY)
target_include_directories(pencilvox_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
