// SPDX-License-Identifier: GPL-3.0-or-later
/// @file vdb_archive.h
/// @brief Reading OpenVDB files that may be damaged, without trusting them.
///
/// OpenVDB 10 reads a length and allocates it before it reads the bytes, and
/// keeps reading from a stream that has run dry: a truncated .vdb made it
/// allocate (and fill) gigabytes for a "string" and print them back in its
/// error message, or loop for minutes over a garbage count (found by
/// fuzzing, native/fuzz). VdbArchive first walks the parts of the file that
/// hold lengths, names and offsets (header, file metadata, each grid's
/// descriptor, metadata and transform name) with every length checked
/// against the file's size, then hands OpenVDB each grid's own bytes only,
/// in memory, through a stream that throws when it runs out: a damaged grid
/// fails fast and cannot spill into the next one. OpenVDB headers stay in
/// the I/O layer.
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pencilvox {

class VdbArchive {
 public:
  struct Grid {
    std::string name;        ///< as written, without OpenVDB's duplicate suffix
    std::string value_type;  ///< "float", "vec3s"... ("" if the grid type is unknown)
    std::uint64_t active_voxels = 0;  ///< from the grid's `file_voxel_count` metadata, 0 if absent
    std::uint32_t compression = 0;    ///< OpenVDB's per-grid compression flags
    std::uint64_t descriptor_begin = 0, grid_begin = 0, grid_end = 0;
    std::uint64_t transform_name_end = 0;  ///< the tree follows the transform's map data
  };

  /// Opens and checks the file. Throws InputError "<path>: <why>" when it is
  /// not a readable OpenVDB file (missing, a folder, damaged, truncated, a
  /// newer OpenVDB format, written without grid offsets).
  explicit VdbArchive(std::string path);

  const std::string& path() const { return path_; }
  const std::vector<Grid>& grids() const { return grids_; }
  const Grid* find(const std::string& name) const;

  /// The file's metadata. InputError when OpenVDB cannot read it.
  openvdb::MetaMap::Ptr metadata() const;

  /// Reads one grid from its own bytes. InputError naming the grid when it
  /// cannot be read.
  openvdb::GridBase::Ptr read_grid(const Grid& grid) const;

 private:
  std::string read_bytes(std::uint64_t begin, std::uint64_t end) const;

  std::string path_;
  std::uint64_t size_ = 0;
  std::string header_;  ///< magic .. uuid, copied into every archive handed to OpenVDB
  std::uint64_t metadata_end_ = 0;
  std::vector<Grid> grids_;
};

/// An exception's message made fit for one line of an error message: control
/// characters replaced, at most `limit` characters.
std::string one_line(const std::string& text, std::size_t limit = 200);

}  // namespace pencilvox
