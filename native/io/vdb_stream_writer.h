// SPDX-License-Identifier: GPL-3.0-or-later
/// @file vdb_stream_writer.h
/// @brief Writes a .vdb file one grid at a time, so that only one grid need
/// exist in memory while a canvas is exported.
///
/// openvdb::io::File::write takes every grid at once: a canvas export then
/// holds all its grids beside the canvas (on a hatched A4 sheet, about 10 GiB
/// of them). This writer lays out the same file, in the same order of
/// calls OpenVDB's Archive::write makes (header, file metadata, grid count,
/// then each grid as Archive::writeGrid lays it out), but takes the grids one by
/// one: the caller builds a grid, writes it and frees it before building the
/// next. Readers see an ordinary .vdb file (OpenVDB, pyopenvdb, Blender).
#pragma once

#include <openvdb/io/Archive.h>
#include <openvdb/io/io.h>

#include <fstream>
#include <set>
#include <string>

namespace pencilvox {

class VdbStreamWriter : private openvdb::io::Archive {
 public:
  /// Opens `path` and writes the header, `meta` and the number of grids
  /// that will follow. `compression` is an OR of openvdb::io::COMPRESS_*.
  VdbStreamWriter(const std::string& path, const openvdb::MetaMap& meta, int grid_count, std::uint32_t compression);
  /// Writes one grid. Names must be unique; exactly grid_count grids are written.
  void write(const openvdb::GridBase& grid);
  /// Flushes and closes the file; throws openvdb::IoError when that fails or
  /// fewer grids were written than announced.
  void close();

 private:
  std::ofstream os_;
  openvdb::io::StreamMetadata::Ptr stream_meta_;
  int expected_ = 0, written_ = 0;
  std::set<std::string> names_;
};

}  // namespace pencilvox
