# SPDX-License-Identifier: GPL-3.0-or-later
# The core: voxel state, drawing document and the sub-models. No OpenVDB, OIIO,
# Python or Blender here (ARCHITECTURE section 1).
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
  memory_estimate.cpp
  optics.cpp
  paper.cpp
  paper_looks.cpp
  pencil.cpp
  preview.cpp
  render_options.cpp
  paper_presets.cpp
  stroke_lanes.cpp
  tool_parsers.cpp
  tools.cpp
  watering.cpp
)
target_include_directories(pencilvox_core PUBLIC ${PROJECT_SOURCE_DIR}/native)
target_link_libraries(pencilvox_core PUBLIC TBB::tbb nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(pencilvox_core PRIVATE -Wall -Wextra)

# The facts that C++ and the add-on share live in data/*.json, once: each is
# compiled in as a string (core/generated/<name>_json.h) that the core parses
# on first use; the add-on reads the same files (core/facts.py).
set(PENCILVOX_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
foreach(name paper_looks paper_presets pigments render_options)
  set(PENCILVOX_DATA_FILE ${name}.json)
  set(PENCILVOX_DATA_SYMBOL k_${name}_json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PENCILVOX_DATA_DIR}/${name}.json)
  file(READ ${PENCILVOX_DATA_DIR}/${name}.json PENCILVOX_DATA_JSON)
  if(PENCILVOX_DATA_JSON MATCHES "\\)pencilvox_json")
    message(FATAL_ERROR "data/${name}.json contains the raw string's delimiter")
  endif()
  configure_file(data_json.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/generated/${name}_json.h @ONLY)
endforeach()
target_include_directories(pencilvox_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
