// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/vdb_stream_writer.h"

#include <openvdb/Grid.h>
#include <openvdb/io/GridDescriptor.h>

#include <cstdint>

namespace pencilvox {

VdbStreamWriter::VdbStreamWriter(const std::string& path, const openvdb::MetaMap& meta, int grid_count,
                                 std::uint32_t compression)
    : expected_(grid_count) {
  os_.open(path, std::ios_base::out | std::ios_base::binary | std::ios_base::trunc);
  if (!os_) OPENVDB_THROW(openvdb::IoError, "could not open " + path + " for writing");
  setCompression(compression);
  // As Archive::write sets up the stream: its metadata (kept alive here),
  // the data compression and the grid statistics flag.
  stream_meta_.reset(new openvdb::io::StreamMetadata);
  openvdb::io::setStreamMetadataPtr(os_, stream_meta_, /*transfer=*/false);
  openvdb::io::setDataCompression(os_, this->compression());
  openvdb::io::setWriteGridStatsMetadata(os_, isGridStatsMetadataEnabled());
  writeHeader(os_, /*seekable=*/true);
  meta.writeMeta(os_);
  const std::int32_t count = grid_count;
  os_.write(reinterpret_cast<const char*>(&count), sizeof(count));
}

void VdbStreamWriter::write(const openvdb::GridBase& grid) {
  if (written_ >= expected_) OPENVDB_THROW(openvdb::IoError, "more grids written than announced");
  if (!names_.insert(grid.getName()).second) OPENVDB_THROW(openvdb::IoError, "two grids named " + grid.getName());
  openvdb::io::GridDescriptor gd(grid.getName(), grid.type(), grid.saveFloatAsHalf());
  // writeGrid takes shared ownership; the caller keeps the grid alive meanwhile.
  writeGrid(gd, openvdb::GridBase::ConstPtr(&grid, [](const openvdb::GridBase*) {}), os_, /*seekable=*/true);
  // Some compression options are set per grid: restore the file's (as Archive::write does).
  openvdb::io::setDataCompression(os_, compression());
  ++written_;
  if (!os_) OPENVDB_THROW(openvdb::IoError, "write failed");
}

void VdbStreamWriter::close() {
  if (written_ != expected_) OPENVDB_THROW(openvdb::IoError, "fewer grids written than announced");
  os_.close();
  if (os_.fail()) OPENVDB_THROW(openvdb::IoError, "could not finish the file");
}

}  // namespace pencilvox
