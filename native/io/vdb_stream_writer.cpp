// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/vdb_stream_writer.h"

#include <openvdb/Grid.h>
#include <openvdb/io/GridDescriptor.h>

#include <cstdint>
#include <memory>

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
  // As Archive::writeGrid lays a grid out, but without its delayed-load
  // metadata: OpenVDB 10 derives that from the grid's tree, which a
  // StreamedGrid (io/streamed_grid.h) does not have, and readers that find
  // it too short fail. Without it they read the leaves in order, as they
  // read files older than the metadata.
  auto grid_meta = std::make_shared<openvdb::io::StreamMetadata>(*stream_meta_);
  grid_meta->setHalfFloat(grid.saveFloatAsHalf());
  openvdb::io::setStreamMetadataPtr(os_, grid_meta, /*transfer=*/false);
  gd.writeHeader(os_);
  const std::int64_t offsets_at = os_.tellp();
  gd.writeStreamPos(os_);  // reserves the offsets; rewritten below once the grid is written
  gd.setGridPos(os_.tellp());
  setGridCompression(os_, grid);  // writes the grid's compression flags
  {
    const openvdb::GridBase::Ptr described = openvdb::ConstPtrCast<openvdb::GridBase>(grid.copyGrid());
    if (isGridStatsMetadataEnabled()) described->addStatsMetadata();
    described->insertMeta(openvdb::GridBase::META_FILE_COMPRESSION,
                          openvdb::StringMetadata(openvdb::io::compressionToString(openvdb::io::getDataCompression(os_))));
    described->writeMeta(os_);
  }
  grid.writeTransform(os_);
  grid.writeTopology(os_);
  gd.setBlockPos(os_.tellp());
  grid.writeBuffers(os_);
  gd.setEndPos(os_.tellp());
  os_.seekp(offsets_at, std::ios_base::beg);
  gd.writeStreamPos(os_);
  gd.seekToEnd(os_);
  // The file's stream metadata and compression again (as Archive::write restores them).
  openvdb::io::setStreamMetadataPtr(os_, stream_meta_, /*transfer=*/false);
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
