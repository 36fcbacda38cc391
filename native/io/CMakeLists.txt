# SPDX-License-Identifier: GPL-3.0-or-later
# The I/O layer converts between the core and files: OpenVDB canvases, JSON
# text, OIIO images. OpenVDB headers stay in this folder (~20 s per TU).
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_library(pencilvox_io STATIC
  atomic_output.cpp
  canvas_file.cpp
  image_file.cpp
  system_memory.cpp
  vdb_archive.cpp
  vdb_stream_writer.cpp
)
target_link_libraries(pencilvox_io PUBLIC pencilvox_core PRIVATE OpenVDB::openvdb PkgConfig::OIIO)
# vdb_archive.cpp checks Blosc chunks before OpenVDB decompresses them.
if(TARGET Blosc::blosc)
  target_link_libraries(pencilvox_io PRIVATE Blosc::blosc)
  target_compile_definitions(pencilvox_io PRIVATE PENCILVOX_HAVE_BLOSC=1)
endif()
target_compile_options(pencilvox_io PRIVATE -Wall -Wextra)
