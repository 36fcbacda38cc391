// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/vdb_archive.h"

#include <fmt/format.h>
#include <openvdb/io/DelayedLoadMetadata.h>
#include <openvdb/io/GridDescriptor.h>
#include <openvdb/io/Stream.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <istream>
#include <sstream>
#include <streambuf>

#ifdef PENCILVOX_HAVE_BLOSC
#include <blosc.h>
#endif

#include "core/error.h"

namespace pencilvox {

namespace {

// File format 222 (per-grid compression) up to this OpenVDB's own. The header
// is then always magic, version, library major and minor, the grid-offsets
// flag and a 36-character UUID.
constexpr std::uint32_t kOldestFileVersion = openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION;
constexpr std::uint64_t kHeaderBytes = 8 + 4 + 4 + 4 + 1 + 36;
constexpr const char* kHalfFloatSuffix = "_HalfFloat";

/// Sequential reads of [pos, end) of the file; every read checked to fit.
class Cursor {
 public:
  Cursor(std::ifstream& in, const std::string& path, std::uint64_t pos, std::uint64_t end)
      : in_(in), path_(path) {
    reset(pos, end);
  }
  void reset(std::uint64_t pos, std::uint64_t end) {
    pos_ = pos, end_ = end;
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
  }
  std::uint64_t pos() const { return pos_; }
  std::uint64_t left() const { return end_ - pos_; }

  template <class T>
  T value(const std::string& what) {
    T v{};
    bytes(reinterpret_cast<char*>(&v), sizeof(T), what);
    return v;
  }
  /// OpenVDB's string: a uint32 length, then the characters.
  std::string string(const std::string& what) {
    const std::uint32_t n = value<std::uint32_t>(what);
    if (n > left()) damaged(fmt::format("{} claims {} bytes, {} are left", what, n, left()));
    std::string s(n, '\0');
    if (n) bytes(s.data(), n, what);
    return s;
  }
  void skip(std::uint64_t n, const std::string& what) {
    if (n > left()) damaged(fmt::format("{} claims {} bytes, {} are left", what, n, left()));
    pos_ += n;
    in_.seekg(static_cast<std::streamoff>(pos_));
  }
  [[noreturn]] void damaged(const std::string& why) const {
    throw InputError(fmt::format("{}: not a readable OpenVDB file (truncated or damaged?): {}", path_, one_line(why)));
  }

 private:
  void bytes(char* out, std::size_t n, const std::string& what) {
    if (n > left()) damaged(fmt::format("{} ends past byte {}", what, end_));
    in_.read(out, static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) damaged(fmt::format("cannot read {}", what));
    pos_ += n;
  }

  std::ifstream& in_;
  const std::string& path_;
  std::uint64_t pos_ = 0, end_ = 0;
};

/// Walks OpenVDB's delayed-load metadata (`file_delayed_load`, one mask byte
/// and one compressed size per leaf, each array raw or Blosc-compressed) as
/// DelayedLoadMetadata::readValue reads it: it sizes its arrays by a count
/// of its own, so that count is bounded by the leaves the grid can hold.
void walk_delayed_load(Cursor& c, std::uint32_t bytes, std::uint64_t max_leaves, const std::string& what) {
  if (bytes == 0) return;
  if (bytes > c.left()) c.damaged(fmt::format("{} claims {} bytes, {} are left", what, bytes, c.left()));
  const std::uint64_t end = c.pos() + bytes;
  const auto count = c.value<std::uint32_t>(what + " count");
  if (count > max_leaves) c.damaged(fmt::format("{} counts {} leaves, the grid has room for {}", what, count, max_leaves));
  // OpenVDB reserves what a Blosc chunk's header says it holds and lets Blosc
  // read as many bytes as that header says it has: both must agree with the
  // count and the chunk.
  auto array = [&](std::uint32_t chunk, std::uint64_t raw_bytes, const char* name) {
    const std::uint64_t n = chunk > 0 ? chunk : raw_bytes;
    if (c.pos() + n > end) c.damaged(fmt::format("{} {} runs past the metadata", what, name));
    if (chunk == 0) return c.skip(n, what);
    if (chunk < 16) c.damaged(fmt::format("{} {} is {} bytes, less than a Blosc header", what, name, chunk));
    char header[16];
    for (char& b : header) b = c.value<char>(what);
    std::uint32_t nbytes, cbytes;
    std::memcpy(&nbytes, header + 4, 4);
    std::memcpy(&cbytes, header + 12, 4);
    // (OpenVDB pads data shorter than 128 bytes to 128 before compressing it.)
    if (nbytes < raw_bytes || nbytes > std::max<std::uint64_t>(raw_bytes, 128) || cbytes > chunk)
      c.damaged(fmt::format("{} {} is a Blosc chunk of {} bytes for {}, expected {} in at most {}", what, name, cbytes,
                            nbytes, raw_bytes, chunk));
    c.skip(chunk - 16, what);
  };
  array(c.value<std::uint32_t>(what + " mask size"), count, "mask");
  const auto sizes = c.value<std::uint32_t>(what + " sizes size");
  if (sizes != 0xffffffffu) array(sizes, std::uint64_t(count) * 8, "sizes");
  if (c.pos() > end) c.damaged(fmt::format("{} runs past its {} bytes", what, bytes));
  c.skip(end - c.pos(), what);
}

/// Walks a MetaMap as MetaMap::readMeta reads it; registered types other
/// than strings must hold exactly their size. Returns `file_voxel_count`.
std::uint64_t walk_metadata(Cursor& c, const std::string& what, std::uint64_t max_leaves = 0) {
  const std::uint32_t count = c.value<std::uint32_t>(what + " count");
  if (count > c.left() / 12) c.damaged(fmt::format("{} claims {} entries", what, count));
  std::uint64_t voxels = 0;
  for (std::uint32_t n = 0; n < count; ++n) {
    const std::string name = c.string(fmt::format("the name of {} entry {}", what, n));
    const std::string type = c.string(fmt::format("the type of {} '{}'", what, name));
    const std::uint32_t bytes = c.value<std::uint32_t>(fmt::format("the size of {} '{}'", what, name));
    if (type == openvdb::io::DelayedLoadMetadata::staticTypeName()) {
      walk_delayed_load(c, bytes, max_leaves, fmt::format("{} '{}'", what, name));
      continue;
    }
    if (type != "string" && openvdb::Metadata::isRegisteredType(type)) {
      const std::uint32_t expected = openvdb::Metadata::createMetadata(type)->size();
      if (bytes != expected)
        c.damaged(fmt::format("{} '{}' of type '{}' holds {} bytes, expected {}", what, name, type, bytes, expected));
      if (name == "file_voxel_count" && type == "int64") {
        voxels = static_cast<std::uint64_t>(c.value<std::int64_t>(what + " 'file_voxel_count'"));
        continue;
      }
    }
    c.skip(bytes, fmt::format("{} '{}'", what, name));
  }
  return voxels;
}

/// A read-only stream over bytes in memory; with exceptions on, a read past
/// their end throws (OpenVDB would otherwise go on reading nothing).
///
/// For a Blosc grid it also guards OpenVDB 10's bloscFromStream, which reads
/// a chunk's int64 size and then (found by fuzzing):
/// - when the size is negative (an uncompressed chunk), reads -size bytes
///   into a buffer of the chunk's expected size *before* comparing the two:
///   a damaged size overflows the heap (later OpenVDB versions compare
///   first). OpenVDB's Blosc writer never writes uncompressed chunks, so that
///   read is refused;
/// - when it is positive, hands the bytes to Blosc, which trusts the chunk's
///   own header and reads past the buffer when it is damaged: the chunk is
///   first checked with blosc_cbuffer_validate.
/// Both are recognised by their pattern: 8 bytes holding a size, then a
/// read of exactly that many bytes (or minus that many), in the tree only
/// (from `tree_begin` on): in the metadata an int64 (a voxel count of 4, say)
/// is often followed by a string length of the same value.
class MemoryBuffer : public std::streambuf {
 public:
  MemoryBuffer(std::string& bytes, bool blosc_grid, std::size_t tree_begin = 0)
      : blosc_grid_(blosc_grid), tree_begin_(static_cast<std::streamsize>(tree_begin)) {
    setg(bytes.data(), bytes.data(), bytes.data() + bytes.size());
  }
  /// Why a read was refused, or "".
  const std::string& refused() const { return refused_; }

 protected:
  std::streamsize xsgetn(char* out, std::streamsize n) override {
    const std::streamsize left = egptr() - gptr();
    const bool in_tree = blosc_grid_ && gptr() - eback() >= tree_begin_;
    if (in_tree && last_was_size_ && n > 0) {
      if (n == -last_size_) return refuse("a Blosc chunk claims to be stored uncompressed");
#ifdef PENCILVOX_HAVE_BLOSC
      std::size_t nbytes = 0;
      if (n == last_size_ && (n > left || blosc_cbuffer_validate(gptr(), static_cast<std::size_t>(n), &nbytes) != 0))
        return refuse("a Blosc chunk is damaged");
#endif
    }
    const std::streamsize got = std::min<std::streamsize>(n, left);
    last_was_size_ = false;
    if (got <= 0) return 0;  // (OpenVDB reads 0 bytes into empty vectors' null data())
    std::memcpy(out, gptr(), static_cast<std::size_t>(got));
    setg(eback(), gptr() + got, egptr());
    if (in_tree && got == 8) {
      std::memcpy(&last_size_, out, 8);
      last_was_size_ = true;
    }
    return got;
  }

  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
    return seekpos(pos_type(base + off), std::ios_base::in);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode) override {
    if (off_type(pos) < 0 || off_type(pos) > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + off_type(pos), egptr());
    last_was_size_ = false;
    return pos;
  }

 private:
  std::streamsize refuse(const char* why) {
    refused_ = why;
    return 0;  // nothing copied: the stream fails and throws
  }

  bool blosc_grid_;
  std::streamsize tree_begin_;
  std::string refused_;
  bool last_was_size_ = false;
  std::int64_t last_size_ = 0;
};

/// OpenVDB (built without log4cplus) prints its warnings about damaged
/// files ("multi-buffer trees are no longer supported") on std::cerr: the
/// CLI's error is then not one line. Silenced while OpenVDB reads.
class QuietCerr {
 public:
  QuietCerr() : saved_(std::cerr.rdbuf(sink_.rdbuf())) {}
  ~QuietCerr() { std::cerr.rdbuf(saved_); }
  QuietCerr(const QuietCerr&) = delete;
  QuietCerr& operator=(const QuietCerr&) = delete;

 private:
  std::ostringstream sink_;
  std::streambuf* saved_;
};

template <class T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

std::string one_line(const std::string& text, std::size_t limit) {
  std::string out;
  for (char ch : text) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(ch);
    out += u < 0x20 || u == 0x7f ? ' ' : ch;
  }
  return out;
}

VdbArchive::VdbArchive(std::string path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path_, ec)) throw InputError(fmt::format("{}: no such file", path_));
  if (fs::is_directory(path_, ec)) throw InputError(fmt::format("{}: is a folder, not a .vdb file", path_));
  std::ifstream in(path_, std::ios::binary);
  size_ = fs::file_size(path_, ec);
  if (!in || ec) throw InputError(fmt::format("{}: cannot open: {}", path_, std::strerror(errno)));
  auto refuse = [&](const std::string& why) {
    throw InputError(fmt::format("{}: not a readable OpenVDB file: {}", path_, why));
  };
  if (size_ < kHeaderBytes) refuse(fmt::format("{} bytes, too short for an OpenVDB header", size_));

  Cursor c(in, path_, 0, size_);
  if (c.value<std::int64_t>("the magic number") != openvdb::OPENVDB_MAGIC) refuse("no OpenVDB magic number");
  const auto version = c.value<std::uint32_t>("the file version");
  if (version > openvdb::OPENVDB_FILE_VERSION)
    refuse(fmt::format("written by a newer OpenVDB (file format {}; this build reads up to {})", version,
                       openvdb::OPENVDB_FILE_VERSION));
  if (version < kOldestFileVersion)
    refuse(fmt::format("file format {} is older than {}, the oldest this build reads", version, kOldestFileVersion));
  c.value<std::uint32_t>("the library major version");
  c.value<std::uint32_t>("the library minor version");
  if (c.value<char>("the grid offsets flag") == 0)
    refuse("written as a stream, without grid offsets (Pencilvox writes and reads files with them)");
  c.skip(36, "the UUID");
  header_ = read_bytes(0, kHeaderBytes);

  walk_metadata(c, "file metadata");
  metadata_end_ = c.pos();
  const auto count = c.value<std::int32_t>("the grid count");
  if (count < 0 || std::uint64_t(count) > c.left() / 40) c.damaged(fmt::format("grid count {}", count));
  for (std::int32_t n = 0; n < count; ++n) {
    Grid g;
    g.descriptor_begin = c.pos();
    const std::string unique_name = c.string(fmt::format("the name of grid {}", n));
    g.name = openvdb::io::GridDescriptor::stripSuffix(unique_name);
    const std::string what = fmt::format("grid '{}'", one_line(g.name, 60));
    std::string type = c.string(what + " type");
    const std::size_t half = std::strlen(kHalfFloatSuffix);
    if (type.size() > half && type.compare(type.size() - half, half, kHalfFloatSuffix) == 0)
      type.resize(type.size() - half);
    c.string(what + " instance parent");
    const auto grid_pos = c.value<std::int64_t>(what + " start");
    const auto block_pos = c.value<std::int64_t>(what + " data start");
    const auto end_pos = c.value<std::int64_t>(what + " end");
    if (grid_pos != static_cast<std::int64_t>(c.pos()) || block_pos < grid_pos || end_pos < block_pos)
      c.damaged(fmt::format("{} has inconsistent offsets {}, {}, {}", what, grid_pos, block_pos, end_pos));
    if (static_cast<std::uint64_t>(end_pos) > size_)
      throw InputError(fmt::format("{}: truncated: {} ends at byte {}, the file has {} bytes", path_, what, end_pos,
                                   size_));
    g.grid_begin = static_cast<std::uint64_t>(grid_pos);
    g.grid_end = static_cast<std::uint64_t>(end_pos);
    if (openvdb::GridBase::isRegistered(type)) g.value_type = openvdb::GridBase::createGrid(type)->valueType();
    // The grid's compression flags, metadata and transform name: what OpenVDB
    // reads before the tree.
    Cursor gc(in, path_, g.grid_begin, static_cast<std::uint64_t>(block_pos));
    g.compression = gc.value<std::uint32_t>(what + " compression");
    // Every leaf takes at least its 64-byte value mask in the file.
    g.active_voxels = walk_metadata(gc, what + " metadata", (g.grid_end - g.grid_begin) / 64 + 1);
    gc.string(what + " transform");
    g.transform_name_end = gc.pos();
    grids_.push_back(std::move(g));
    c.reset(grids_.back().grid_end, size_);
  }
}

const VdbArchive::Grid* VdbArchive::find(const std::string& name) const {
  for (const auto& g : grids_)
    if (g.name == name) return &g;
  return nullptr;
}

std::string VdbArchive::read_bytes(std::uint64_t begin, std::uint64_t end) const {
  std::ifstream in(path_, std::ios::binary);
  std::string bytes(end - begin, '\0');
  in.seekg(static_cast<std::streamoff>(begin));
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in) throw InputError(fmt::format("{}: cannot read bytes {} .. {}", path_, begin, end));
  return bytes;
}

openvdb::MetaMap::Ptr VdbArchive::metadata() const {
  std::string bytes = header_ + read_bytes(kHeaderBytes, metadata_end_);
  append(bytes, std::int32_t(0));  // no grids
  try {
    MemoryBuffer buffer(bytes, /*blosc_grid=*/false);
    std::istream is(&buffer);
    is.exceptions(std::ios::failbit | std::ios::badbit);
    const QuietCerr quiet;
    openvdb::io::Stream stream(is, /*delayLoad=*/false);
    return stream.getMetadata();
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: file metadata cannot be read: {}", path_, one_line(e.what())));
  }
}

openvdb::GridBase::Ptr VdbArchive::read_grid(const Grid& grid) const {
  // An archive of this one grid: the file's header, no metadata, one grid.
  std::string bytes = header_;
  append(bytes, std::uint32_t(0));
  append(bytes, std::int32_t(1));
  bytes += read_bytes(grid.descriptor_begin, grid.grid_end);
  const bool blosc_only = (grid.compression & openvdb::io::COMPRESS_BLOSC) && !(grid.compression & openvdb::io::COMPRESS_ZIP);
  // The tree starts after the transform's map, past the end of its name.
  const std::size_t tree_begin = header_.size() + 8 + (grid.transform_name_end - grid.descriptor_begin);
  MemoryBuffer buffer(bytes, /*blosc_grid=*/blosc_only, tree_begin);
  try {
    std::istream is(&buffer);
    is.exceptions(std::ios::failbit | std::ios::badbit);
    const QuietCerr quiet;
    openvdb::io::Stream stream(is, /*delayLoad=*/false);
    const openvdb::GridPtrVecPtr grids = stream.getGrids();
    if (!grids || grids->size() != 1 || !(*grids)[0]) throw std::runtime_error("no grid in its bytes");
    return (*grids)[0];
  } catch (const std::exception& e) {
    const std::string why = buffer.refused().empty() ? one_line(e.what()) : buffer.refused();
    throw InputError(
        fmt::format("{}: grid '{}' cannot be read (truncated or damaged file?): {}", path_, one_line(grid.name, 60), why));
  }
}

}  // namespace pencilvox
