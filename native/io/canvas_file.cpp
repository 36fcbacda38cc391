// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/canvas_file.h"

#include <fmt/format.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>

#include "core/error.h"
#include "core/paper.h"
#include "core/document.h"
#include "core/json_reader.h"
#include "core/large_buffer.h"
#include "core/memory_estimate.h"
#include "io/atomic_output.h"
#include "io/render_paper.h"
#include "io/vdb_archive.h"
#include "io/streamed_grid.h"
#include "io/vdb_stream_writer.h"

namespace pencilvox {

namespace {

using openvdb::Coord;
using openvdb::CoordBBox;
using openvdb::FloatGrid;
using openvdb::Vec3SGrid;
using DenseZYX = openvdb::tools::Dense<float, openvdb::tools::LayoutZYX>;

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

constexpr const char* kPulp = "pulp";
constexpr const char* kTalc = "talc";
constexpr const char* kPigment = "pigment";
constexpr const char* kDensity = "density";  // format 1 only
constexpr const char* kPaper = "paper";      // format 2 and 3: io/render_paper.h
constexpr const char* kPigmentK = "pigment_k";
constexpr const char* kPigmentS = "pigment_s";
constexpr const char* kPigmentSoluble = "pigment_soluble";  // format 1 and 2 only
constexpr const char* kPigmentBinder = "pigment_binder";    // format 1 and 2 only

CoordBBox paper_bbox(const Canvas& c) {
  return CoordBBox(Coord(0, 0, 0), Coord(c.size_x() - 1, c.size_y() - 1, c.paper_depth() - 1));
}

template <class GridT>
typename GridT::Ptr new_grid(const char* name, const openvdb::math::Transform::Ptr& xform) {
  auto grid = GridT::create(typename GridT::ValueType(0));
  grid->setName(name);
  grid->setTransform(xform);
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  return grid;
}

openvdb::MetaMap file_metadata(const Drawing& drawing, const char* layer) {
  const Canvas& c = drawing.canvas;
  openvdb::MetaMap meta;
  meta.insertMeta("pencilvox_format", openvdb::StringMetadata(kVdbFormat));
  meta.insertMeta("pencilvox_layer", openvdb::StringMetadata(layer));
  meta.insertMeta("pencilvox_size_x", openvdb::Int64Metadata(c.size_x()));
  meta.insertMeta("pencilvox_size_y", openvdb::Int64Metadata(c.size_y()));
  meta.insertMeta("pencilvox_size_z", openvdb::Int64Metadata(c.size_z()));
  meta.insertMeta("pencilvox_paper_depth", openvdb::Int64Metadata(c.paper_depth()));
  meta.insertMeta("pencilvox_voxel_size_mm", openvdb::FloatMetadata(c.shape().voxel_size_mm));
  meta.insertMeta("pencilvox_solid_threshold", openvdb::FloatMetadata(c.solid_threshold()));
  meta.insertMeta("pencilvox_document", openvdb::StringMetadata(drawing.document.dump()));
  meta.insertMeta("pencilvox_applied_operations",
                  openvdb::Int64Metadata(static_cast<std::int64_t>(drawing.applied_operations)));
  return meta;
}

/// The compression of the pigment file's grids: only the active mask's.
constexpr std::uint32_t kPigmentFileCompression = openvdb::io::COMPRESS_ACTIVE_MASK;

/// Writes a file of `count` grids, each built by make(n) only when its turn
/// comes and freed once written: the export holds one grid beside the canvas,
/// not all of them (io/vdb_stream_writer.h). `compress`: Blosc (or zip) on top
/// of the active-mask compression. Pigment files rewritten after every stroke
/// skip it: floats of pigment compress poorly and the time matters more than
/// the bytes there.
void write_grids(const std::string& path, const openvdb::MetaMap& meta, bool compress, int count,
                 const std::function<openvdb::GridBase::Ptr(int)>& make) {
  write_atomically(path, [&](const std::string& temporary) {
    try {
      const std::uint32_t codec = openvdb::io::Archive::hasBloscCompression() ? openvdb::io::COMPRESS_BLOSC
                                                                              : openvdb::io::COMPRESS_ZIP;
      VdbStreamWriter file(temporary, meta, count, kPigmentFileCompression | (compress ? codec : 0u));
      for (int n = 0; n < count; ++n) file.write(*make(n));
      file.close();
    } catch (const openvdb::Exception& e) {
      throw InputError(fmt::format("{}: cannot write: {}", path, e.what()));
    }
  });
}

using LeafMask = openvdb::util::NodeMask<3>;

/// Voxel offset inside a leaf, as LeafNode stores it (z fastest).
constexpr int leaf_offset(int di, int dj, int dk) { return (di << 6) | (dj << 3) | dk; }

/// A streamed grid's leaves: fill(origin, values) at each of `count`
/// candidate origins origin_of(n), made concurrently a chunk at a time, kept
/// where some voxel is active. No list of candidates or of their masks: on a
/// blank A4 sheet those would cost 50 MB beside the leaves.
template <class Value, class OriginOf, class Fill>
std::vector<StreamedLeaf> find_leaves(std::size_t count, const OriginOf& origin_of, const Fill& fill) {
  constexpr std::size_t kChunk = 1 << 14;
  std::vector<StreamedLeaf> leaves;
  leaves.reserve(count);  // at most one each: no regrowth, which would hold two copies at once
  std::vector<StreamedLeaf> chunk(std::min(count, kChunk));
  for (std::size_t first = 0; first < count; first += kChunk) {
    const std::size_t size = std::min(kChunk, count - first);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, size), [&](const tbb::blocked_range<std::size_t>& r) {
      Value values[512];
      for (std::size_t n = r.begin(); n < r.end(); ++n) {
        chunk[n].origin = origin_of(first + n);
        chunk[n].mask = fill(chunk[n].origin, values);
      }
    });
    for (std::size_t n = 0; n < size; ++n)
      if (!chunk[n].mask.isOff()) leaves.push_back(chunk[n]);
  }
  return leaves;
}

template <class GridT>
std::shared_ptr<StreamedGrid<GridT>> streamed_grid(const char* name, const openvdb::math::Transform::Ptr& xform,
                                                    std::vector<StreamedLeaf> leaves,
                                                    typename StreamedGrid<GridT>::MakeRecord make) {
  auto grid = std::make_shared<StreamedGrid<GridT>>(name, xform, std::move(leaves), std::move(make));
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  return grid;
}

/// The stored paper (io/render_paper.h): pulp + talc at render precision,
/// streamed from the canvas leaf by leaf (io/streamed_grid.h): the export
/// holds no copy of the sheet's paper. Zeros stay inactive.
openvdb::GridBase::Ptr paper_grid(const Canvas& c, const openvdb::math::Transform::Ptr& xform) {
  const int nx = c.size_x(), ny = c.size_y(), depth = c.paper_depth();
  const float threshold = c.solid_threshold();
  auto fill = [&c, nx, ny, depth, threshold](const Coord& o, float* values) {
    LeafMask mask;
    std::fill_n(values, 512, 0.f);
    for (int di = 0; di < 8 && o.x() + di < nx; ++di)
      for (int dj = 0; dj < 8 && o.y() + dj < ny; ++dj) {
        const int i = o.x() + di, j = o.y() + dj;
        const Canvas::PigmentColumn column = c.pigment_column(i, j);
        const std::size_t paper = c.paper_index(i, j, 0);
        for (int dk = 0; dk < 8 && o.z() + dk < depth; ++dk) {
          const int k = o.z() + dk;
          const float v = render_paper_occupancy(c.paper_occupancy(paper + k), column.amount ? column.amount_at(k) : 0.f, threshold);
          if (v != 0.f) values[leaf_offset(di, dj, dk)] = v, mask.setOn(leaf_offset(di, dj, dk));
        }
      }
    return mask;
  };
  // Every 8 x 8 x 8 block of the paper layers, x slowest and z fastest.
  const std::size_t bx = (nx + 7) / 8, by = (ny + 7) / 8, bz = (depth + 7) / 8;
  const auto origin_of = [by, bz](std::size_t n) {
    return Coord(int(n / (by * bz)) * 8, int(n / bz % by) * 8, int(n % bz) * 8);
  };
  std::vector<StreamedLeaf> leaves = find_leaves<float>(bx * by * bz, origin_of, fill);
  return streamed_grid<FloatGrid>(kPaper, xform, std::move(leaves),
                                  [fill](const StreamedLeaf& leaf, std::uint32_t compression,
                                         std::string& scratch) -> const std::string& {
                                    float values[512];
                                    fill(leaf.origin, values);
                                    append_leaf_record(scratch, leaf.mask, values, compression, 0.f);
                                    return scratch;
                                  });
}

}  // namespace

/// What the last pigment file made of each tile, per channel: the leaves
/// and their records, valid while the tile's version is the same.
struct PigmentFileWriter::Records {
  struct Tile {
    std::uint64_t version = 0;
    std::vector<StreamedLeaf> leaves;
    std::vector<std::string> records;  ///< per leaf; empty: not made yet
  };
  std::uint64_t canvas = 0;
  std::vector<Tile> channels[3];
};

namespace {

/// One pigment channel as a streamed grid: value(v) of every pigment voxel
/// for which keep(v) holds. A canvas tile's columns are whole leaves, so
/// each leaf lies in one tile. With `cache`, a tile whose version did not
/// change gives its leaves and records from there; they are made otherwise
/// and kept for the next file.
template <class GridT, class ValueOf, class Keep>
openvdb::GridBase::Ptr pigment_grid(const Canvas& c, const char* name, const openvdb::math::Transform::Ptr& xform,
                                    ValueOf value, Keep keep, std::vector<PigmentFileWriter::Records::Tile>* cache) {
  static_assert(Canvas::kTile % 8 == 0, "pigment tiles must be made of whole leaves");
  using Value = typename GridT::ValueType;
  const int nx = c.size_x(), ny = c.size_y();
  auto fill = [&c, nx, ny, value, keep](const Coord& o, Value* values) {
    LeafMask mask;
    std::fill_n(values, 512, openvdb::zeroVal<Value>());
    for (int di = 0; di < 8 && o.x() + di < nx; ++di)
      for (int dj = 0; dj < 8 && o.y() + dj < ny; ++dj) {
        const Canvas::PigmentColumn column = c.pigment_column(o.x() + di, o.y() + dj);
        if (!column.amount) continue;
        for (int k = std::max(o.z(), column.z_begin), end = std::min(o.z() + 8, column.z_end); k < end; ++k) {
          const PigmentVoxel v = column.voxel(k);
          if (v.amount == 0.f || !keep(v)) continue;
          values[leaf_offset(di, dj, k - o.z())] = value(v);
          mask.setOn(leaf_offset(di, dj, k - o.z()));
        }
      }
    return mask;
  };
  // Every leaf of every tile over its window, found per tile.
  const std::vector<std::size_t> slots = c.pigment_tile_slots();
  std::vector<std::vector<StreamedLeaf>> per_tile(slots.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slots.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    Value values[512];
    for (std::size_t n = r.begin(); n < r.end(); ++n) {
      const std::size_t slot = slots[n];
      const std::uint64_t version = c.tile_version(slot);
      if (cache && (*cache)[slot].version == version) {
        per_tile[n] = (*cache)[slot].leaves;
        continue;
      }
      // The tile's corner and window, from any of its columns.
      const int ti = int(slot % std::size_t((nx + Canvas::kTile - 1) / Canvas::kTile)) * Canvas::kTile;
      const int tj = int(slot / std::size_t((nx + Canvas::kTile - 1) / Canvas::kTile)) * Canvas::kTile;
      const Canvas::PigmentColumn window = c.pigment_column(ti, tj);
      for (int x = ti; x < std::min(nx, ti + Canvas::kTile); x += 8)
        for (int y = tj; y < std::min(ny, tj + Canvas::kTile); y += 8)
          for (int z = window.z_begin & ~7; z < window.z_end; z += 8) {
            const LeafMask mask = fill(Coord(x, y, z), values);
            if (!mask.isOff()) per_tile[n].push_back({Coord(x, y, z), mask});
          }
      if (cache) {
        auto& t = (*cache)[slot];
        t.version = version, t.leaves = per_tile[n];
        t.records.assign(t.leaves.size(), std::string());
      }
    }
  });
  std::vector<StreamedLeaf> leaves;
  for (auto& tile : per_tile) leaves.insert(leaves.end(), tile.begin(), tile.end());
  return streamed_grid<GridT>(
      name, xform, std::move(leaves),
      [&c, fill, cache](const StreamedLeaf& leaf, std::uint32_t compression,
                        std::string& scratch) -> const std::string& {
        std::string* kept = nullptr;
        if (cache && compression == kPigmentFileCompression) {
          auto& t = (*cache)[c.tile_slot(leaf.origin.x(), leaf.origin.y())];
          for (std::size_t m = 0; m < t.leaves.size() && !kept; ++m)
            if (t.leaves[m].origin == leaf.origin) kept = &t.records[m];
          if (kept && !kept->empty()) return *kept;
        }
        Value values[512];
        fill(leaf.origin, values);
        std::string& out = kept ? *kept : scratch;
        append_leaf_record(out, leaf.mask, values, compression, openvdb::zeroVal<Value>());
        return out;
      });
}

/// Pigment grid n, in the order of the format's table: amount, K and S,
/// what renderers need (format 3 stores nothing else: the solver's medium,
/// solubility and binder, is drawn again from the document). `cache`: the
/// pigment file writer's.
openvdb::GridBase::Ptr pigment_channel(const Canvas& c, int n, const openvdb::math::Transform::Ptr& xform,
                                       PigmentFileWriter::Records* cache = nullptr) {
  auto all = [](const PigmentVoxel&) { return true; };
  auto tiles = [&](int channel) { return cache ? &cache->channels[channel] : nullptr; };
  switch (n) {
    case 0: return pigment_grid<FloatGrid>(c, kPigment, xform, [](const PigmentVoxel& v) { return v.amount; }, all, tiles(0));
    case 1:
      return pigment_grid<Vec3SGrid>(c, kPigmentK, xform,
                                     [](const PigmentVoxel& v) { return openvdb::Vec3s(v.k.r, v.k.g, v.k.b); }, all,
                                     tiles(1));
    default:
      return pigment_grid<Vec3SGrid>(c, kPigmentS, xform,
                                     [](const PigmentVoxel& v) { return openvdb::Vec3s(v.s.r, v.s.g, v.s.b); }, all,
                                     tiles(2));
  }
}
constexpr int kRenderChannels = 3;  // amount, K, S

openvdb::math::Transform::Ptr canvas_transform(const Canvas& c) {
  // The grids' transform is in metres. OpenVDB refuses a scale map whose
  // determinant (the voxel's volume) is under 3 x its double tolerance, an edge
  // of 1.443e-5 m: the document's range (data/paper_presets.json) starts above
  // it; a canvas read from an older file may not, and is refused by name here.
  const double edge_m = double(c.shape().voxel_size_mm) / 1000.0;
  const double min_edge_m = std::cbrt(3.0 * openvdb::math::Tolerance<double>::value());
  if (!(edge_m >= min_edge_m))
    throw InputError(fmt::format("paper.voxel_size_mm: a voxel of {} mm is smaller than OpenVDB can store "
                                 "(at least {:.5f} mm)",
                                 c.shape().voxel_size_mm, min_edge_m * 1000.0));
  return openvdb::math::Transform::createLinearTransform(edge_m);
}

}  // namespace

void write_pigment_vdb(const Drawing& drawing, const std::string& path) {
  PigmentFileWriter once(/*keep_records=*/false);
  once.write(drawing, path);
}

PigmentFileWriter::PigmentFileWriter(bool keep_records) : records_(keep_records ? new Records : nullptr) {}
PigmentFileWriter::~PigmentFileWriter() = default;

void PigmentFileWriter::write(const Drawing& drawing, const std::string& path) {
  init_openvdb();
  // A pigment-only file is a render layer, rewritten after every stroke.
  const Canvas& c = drawing.canvas;
  if (records_ && records_->canvas != c.identity()) {
    records_->canvas = c.identity();
    const std::size_t slots = c.tile_slot(c.size_x() - 1, c.size_y() - 1) + 1;
    for (auto& channel : records_->channels) channel.assign(slots, Records::Tile());
  }
  const auto xform = canvas_transform(c);
  write_grids(path, file_metadata(drawing, "pigment"), /*compress=*/false, kRenderChannels,
              [&](int n) { return pigment_channel(c, n, xform, records_.get()); });
}

void write_drawing_vdb(const Drawing& drawing, const std::string& path) {
  init_openvdb();
  const Canvas& c = drawing.canvas;
  const auto xform = canvas_transform(c);
  // The paper first, then the pigment channels (the format's table).
  write_grids(path, file_metadata(drawing, "all"), /*compress=*/true, 1 + kRenderChannels, [&](int n) {
    return n == 0 ? openvdb::GridBase::Ptr(paper_grid(c, xform)) : pigment_channel(c, n - 1, xform);
  });
}

namespace {

[[noreturn]] void bad_file(const std::string& path, const std::string& why) {
  throw InputError(fmt::format("{}: {}", path, why));
}

template <class MetaT>
auto meta_value(const openvdb::MetaMap& meta, const std::string& path, const char* key) {
  auto m = meta.getMetadata<MetaT>(key);
  if (!m) bad_file(path, fmt::format("metadata '{}' is missing or of the wrong type", key));
  return m->value();
}

std::int64_t meta_int(const openvdb::MetaMap& meta, const std::string& path, const char* key, std::int64_t lo,
                      std::int64_t hi) {
  const std::int64_t v = meta_value<openvdb::Int64Metadata>(meta, path, key);
  if (v < lo || v > hi) bad_file(path, fmt::format("metadata '{}' must be in [{}, {}], got {}", key, lo, hi, v));
  return v;
}

/// The grid's entry, from the file's descriptors: its voxels are not read.
const VdbArchive::Grid* find_grid(const VdbArchive& file, const std::string& path, const char* name,
                                  const char* type_name) {
  const VdbArchive::Grid* entry = file.find(name);
  if (!entry) bad_file(path, fmt::format("missing grid '{}'", name));
  if (entry->value_type != type_name)
    bad_file(path, fmt::format("grid '{}' must be of type {}, is {}", name, type_name,
                               entry->value_type.empty() ? "of an unknown type" : entry->value_type));
  return entry;
}

// Every grid of a canvas file and its type, by format version.
constexpr std::pair<const char*, const char*> kFormat1Grids[] = {
    {kPulp, "float"},          {kTalc, "float"},           {kPigment, "float"},
    {kDensity, "float"},       {kPigmentK, "vec3s"},       {kPigmentS, "vec3s"},
    {kPigmentSoluble, "float"}, {kPigmentBinder, "float"},
};
constexpr std::pair<const char*, const char*> kFormat2Grids[] = {
    {kPaper, "float"},    {kPigment, "float"},        {kPigmentK, "vec3s"},
    {kPigmentS, "vec3s"}, {kPigmentSoluble, "float"}, {kPigmentBinder, "float"},
};
constexpr std::pair<const char*, const char*> kFormat3Grids[] = {
    {kPaper, "float"}, {kPigment, "float"}, {kPigmentK, "vec3s"}, {kPigmentS, "vec3s"},
};

/// Every grid of a file of this version is there, with its type: the first
/// missing one named in the order of the format's table (the paper first).
void find_format_grids(const VdbArchive& file, const std::string& path, int version) {
  auto find_all = [&](const auto& table) {
    for (const auto& [name, type] : table) find_grid(file, path, name, type);
  };
  if (version == 1) find_all(kFormat1Grids);
  else if (version == 2) find_all(kFormat2Grids);
  else find_all(kFormat3Grids);
}

template <class GridT>
typename GridT::Ptr read_grid(const VdbArchive& file, const std::string& path, const char* name,
                              const char* type_name) {
  const VdbArchive::Grid* entry = find_grid(file, path, name, type_name);
  auto grid = openvdb::gridPtrCast<GridT>(file.read_grid(*entry));
  if (!grid) bad_file(path, fmt::format("grid '{}' must be of type {}", name, type_name));
  return grid;
}

void check_inside(const openvdb::GridBase& grid, const CoordBBox& allowed, const std::string& path) {
  const CoordBBox box = grid.evalActiveVoxelBoundingBox();
  if (box.empty()) return;
  if (!allowed.isInside(box))
    bad_file(path, fmt::format("grid '{}' has voxels in {} .. {}, outside the canvas {} .. {}", grid.getName(),
                               box.min().asVec3i().str(), box.max().asVec3i().str(), allowed.min().asVec3i().str(),
                               allowed.max().asVec3i().str()));
}

void check_unit_range(const float* data, std::size_t n, const char* name, const std::string& path) {
  std::atomic<bool> bad{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i)
      if (!(data[i] >= 0.f && data[i] <= 1.f)) bad.store(true);
  });
  if (bad) bad_file(path, fmt::format("grid '{}' has values outside [0, 1] or not finite", name));
}

/// What a canvas file's metadata says, checked: the format, the shape, the
/// document and how many of its operations were applied.
struct CanvasHeader {
  int version = kVdbFormatVersion;
  CanvasShape shape;
  std::int64_t applied = 0;
  Json document;
};

CanvasHeader read_header(const VdbArchive& file, const std::string& path) {
  const openvdb::MetaMap::Ptr meta = file.metadata();
  auto format = meta->getMetadata<openvdb::StringMetadata>("pencilvox_format");
  if (!format) bad_file(path, "not a Pencilvox canvas (no 'pencilvox_format' metadata)");
  const std::string prefix = "pencilvox.vdb/";
  const std::string& f = format->value();
  int version = 0;
  if (f.rfind(prefix, 0) == 0 && f.size() > prefix.size() && f.size() < prefix.size() + 9 &&
      f.find_first_not_of("0123456789", prefix.size()) == std::string::npos)
    version = std::stoi(f.substr(prefix.size()));
  if (version > kVdbFormatVersion)
    bad_file(path, fmt::format("written by a newer Pencilvox ('{}'); this version reads up to '{}'", f, kVdbFormat));
  if (version < 1) bad_file(path, fmt::format("unknown format '{}'; this version reads '{}'", f, kVdbFormat));

  CanvasHeader header;
  header.version = version;
  CanvasShape& shape = header.shape;
  shape.size_x = static_cast<int>(meta_int(*meta, path, "pencilvox_size_x", 1, 32768));
  shape.size_y = static_cast<int>(meta_int(*meta, path, "pencilvox_size_y", 1, 32768));
  shape.paper_depth = static_cast<int>(meta_int(*meta, path, "pencilvox_paper_depth", 1, 255));
  shape.size_z = static_cast<int>(meta_int(*meta, path, "pencilvox_size_z", shape.paper_depth, Canvas::kMaxSizeZ));
  shape.voxel_size_mm = meta_value<openvdb::FloatMetadata>(*meta, path, "pencilvox_voxel_size_mm");
  shape.solid_threshold = meta_value<openvdb::FloatMetadata>(*meta, path, "pencilvox_solid_threshold");
  header.applied = meta_int(*meta, path, "pencilvox_applied_operations", 0, INT64_MAX);
  try {
    header.document = parse_json_text(meta_value<openvdb::StringMetadata>(*meta, path, "pencilvox_document"),
                               "metadata 'pencilvox_document'");
  } catch (const InputError& e) {
    bad_file(path, e.what());
  }

  return header;
}

/// A file's document, parsed: what its exact paper (format 2) or its whole
/// exact canvas (format 3) is made of.
Document stored_document(const Json& document, const std::string& path) {
  try {
    return parse_document_json(document);
  } catch (const InputError& e) {
    bad_file(path, fmt::format("metadata 'pencilvox_document': {}", e.what()));
  }
}

/// The document's paper must have the canvas's shape to make its paper.
void check_document_shape(const Document& doc, const CanvasShape& shape, const std::string& path) {
  const CanvasShape want = paper_shape(doc.paper);
  if (want.size_x != shape.size_x || want.size_y != shape.size_y || want.paper_depth != shape.paper_depth ||
      want.voxel_size_mm != shape.voxel_size_mm || want.solid_threshold != shape.solid_threshold)
    bad_file(path, "the document's paper does not have the canvas's shape, voxel size or solid threshold");
}

/// The exact paper of a format 2 file: its document's paper and seed.
void regenerate_paper(Drawing& d, const std::string& path) {
  const Document doc = stored_document(d.document, path);
  check_document_shape(doc, d.canvas.shape(), path);
  generate_paper(d.canvas, doc.paper, doc.seed);
}

/// The regenerated paper must round to the stored one everywhere: else this
/// build makes other paper from the same document (a changed generator) and
/// continuing the canvas would not give the voxels of drawing it in one go.
void check_regenerated_paper(const Canvas& c, const float* stored, const std::string& path) {
  const int nx = c.size_x(), ny = c.size_y(), depth = c.paper_depth();
  const float threshold = c.solid_threshold();
  std::atomic<std::int64_t> first_bad{-1};
  tbb::parallel_for(tbb::blocked_range<int>(0, nx), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i)
      for (int j = 0; j < ny; ++j) {
        const Canvas::PigmentColumn column = c.pigment_column(i, j);
        for (int k = 0; k < depth; ++k) {
          const std::size_t n = c.paper_index(i, j, k);
          const float pigment = column.amount ? column.amount_at(k) : 0.f;
          if (render_paper_occupancy(c.paper_occupancy(n), pigment, threshold) != stored[n]) {
            std::int64_t none = -1;
            first_bad.compare_exchange_strong(none, static_cast<std::int64_t>(n));
          }
        }
      }
  });
  if (first_bad >= 0) {
    const auto n = static_cast<std::size_t>(first_bad.load());
    const int k = static_cast<int>(n % std::size_t(depth)), j = static_cast<int>(n / std::size_t(depth) % std::size_t(ny)),
              i = static_cast<int>(n / std::size_t(depth) / std::size_t(ny));
    bad_file(path, fmt::format("the paper this version makes from the file's document differs from the file's "
                               "(first at [{}, {}, {}]: {} stored, {} made): it cannot be continued exactly; "
                               "previews and renders still read it",
                               i, j, k, stored[n], c.paper_occupancy(n)));
  }
}

/// The exact canvas of a format 3 file: its document drawn again, by this
/// version (a version that draws differently continues its own drawing of
/// the document, as drawing it in one go would). Refused beforehand when
/// the drawing would pass `max_bytes`.
Drawing draw_again(const CanvasHeader& header, const std::string& path, std::size_t max_bytes,
                   ProgressSink& progress) {
  const Document doc = stored_document(header.document, path);
  check_document_shape(doc, header.shape, path);
  if (doc.operations.size() != static_cast<std::size_t>(header.applied))
    bad_file(path, fmt::format("metadata 'pencilvox_applied_operations' is {}, but its document has {} operations",
                               header.applied, doc.operations.size()));
  MemoryJob job;
  job.export_canvas = false;  // what the caller then does is its own estimate's
  const MemoryEstimate e = estimate_memory(doc, job);
  if (e.peak() > max_bytes)
    bad_file(path, fmt::format("drawing its document again needs {}, more than the limit of {} (raise it with "
                               "--max-memory)",
                               describe(e), short_bytes(max_bytes)));
  try {
    return draw_document(doc, progress, max_bytes);
  } catch (const InputError& err) {
    bad_file(path, fmt::format("drawing its document again: {}", err.what()));
  }
}

}  // namespace

StoredDocument read_drawing_document(const std::string& path) {
  init_openvdb();
  const VdbArchive file(path);
  CanvasHeader header = read_header(file, path);
  StoredDocument stored;
  if (header.version >= 3) stored.drawn_again = stored_document(header.document, path);
  stored.document = std::move(header.document);
  return stored;
}

Drawing read_drawing_vdb(const std::string& path, std::size_t max_bytes, CanvasPrecision precision,
                         ProgressSink& progress) {
  init_openvdb();
  // VdbArchive checks the file's structure before OpenVDB reads it, and
  // gives OpenVDB one grid's bytes at a time (damaged files, vdb_archive.h).
  const VdbArchive file(path);
  CanvasHeader header = read_header(file, path);
  const CanvasShape& shape = header.shape;
  const std::size_t need = Canvas::estimate_bytes(shape);
  if (need > max_bytes)
    bad_file(path, fmt::format("a {} x {} x {} canvas needs {}, more than the limit of {} (raise it with --max-memory)",
                               shape.size_x, shape.size_y, shape.paper_depth, format_bytes(need),
                               format_bytes(max_bytes)));
  if (header.version >= 3 && precision == CanvasPrecision::Exact) {
    // The stored grids are read (and checked) as a renderer reads them, so
    // that a damaged file is refused as by any read, then dropped: the
    // exact canvas is the document's.
    read_drawing_vdb(path, max_bytes, CanvasPrecision::Render);
    return draw_again(header, path, max_bytes, progress);
  }
  std::unique_ptr<Drawing> d;
  try {
    d.reset(new Drawing{std::move(header.document), static_cast<std::size_t>(header.applied), Canvas(shape)});
  } catch (const InputError& e) {
    bad_file(path, e.what());
  }
  Canvas& c = d->canvas;

  // Every grid there, with its type, before any is read.
  find_format_grids(file, path, header.version);
  const CoordBBox paper = paper_bbox(c);
  const CoordBBox whole(Coord(0, 0, 0), Coord(c.size_x() - 1, c.size_y() - 1, c.size_z() - 1));

  // Format 2 stores the paper at render precision (io/render_paper.h): kept
  // as pulp (talc 0) when that is all the reader asks for, else the exact
  // paper is regenerated from the document and checked against it.
  LargeArray<float> stored_paper;
  // Densities read into floats, then packed into the canvas
  // (core/packed_paper.h) on the paper's grid of 1/4096: render precision's
  // steps of 1/256 lie on it, as do format 1's exact densities (rounded to
  // it, and talc to what pulp leaves, should a file hold others).
  auto pack = [&c](const float* pulp, const float* talc) {  // format 1
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, c.paper_voxel_count(), 1 << 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t n = r.begin(); n < r.end(); ++n) {
                          const int p = static_cast<int>(std::lround(pulp[n] * kPaperSteps));
                          const int t = static_cast<int>(std::lround(talc[n] * kPaperSteps));
                          c.set_paper_steps(n, p, std::min(t, kPaperSteps - p));
                        }
                      });
  };
  if (header.version == 1) {
    auto pulp = read_grid<FloatGrid>(file, path, kPulp, "float");
    auto talc = read_grid<FloatGrid>(file, path, kTalc, "float");
    read_grid<FloatGrid>(file, path, kDensity, "float");  // derived; present in every format 1 file
    check_inside(*pulp, paper, path);
    check_inside(*talc, paper, path);
    LargeArray<float> pulp_data(c.paper_voxel_count()), talc_data(c.paper_voxel_count());
    for (auto [grid, data] : {std::pair{pulp, pulp_data.data()}, std::pair{talc, talc_data.data()}}) {
      DenseZYX dense(paper, data);
      openvdb::tools::copyToDense(*grid, dense);
      check_unit_range(data, c.paper_voxel_count(), grid->getName().c_str(), path);
    }
    pack(pulp_data.data(), talc_data.data());
  } else {
    auto stored = read_grid<FloatGrid>(file, path, kPaper, "float");
    if (precision == CanvasPrecision::Exact) {
      check_inside(*stored, paper, path);
      stored_paper = LargeArray<float>(c.paper_voxel_count());
      DenseZYX dense(paper, stored_paper.data());
      openvdb::tools::copyToDense(*stored, dense);
      check_unit_range(stored_paper.data(), c.paper_voxel_count(), kPaper, path);
      regenerate_paper(*d, path);
    } else {
      // Leaf by leaf straight into the packed paper (its inactive voxels
      // are 0 already): no sheet of floats between the file and the canvas.
      std::vector<const FloatGrid::TreeType::LeafNodeType*> leaves;
      stored->tree().getNodes(leaves);
      // Bounds are checked voxel by voxel here (a whole-tree bounding box
      // is a pass of its own); check_inside then names what lies outside.
      std::atomic<bool> bad{false}, outside{false};
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.begin(); n < r.end(); ++n)
          for (auto it = leaves[n]->cbeginValueOn(); it; ++it) {
            const float v = *it;
            const Coord ijk = it.getCoord();
            if (!paper.isInside(ijk)) {
              outside.store(true);
              continue;
            }
            if (!(v >= 0.f && v <= 1.f)) {
              bad.store(true);
              continue;
            }
            // v >= 0: rounding by truncation of v + 1/2 (lround is a libm call).
            c.set_paper_steps(c.paper_index(ijk.x(), ijk.y(), ijk.z()), static_cast<int>(v * kPaperSteps + 0.5f), 0);
          }
      });
      if (outside) check_inside(*stored, paper, path);
      if (bad) bad_file(path, fmt::format("grid '{}' has values outside [0, 1] or not finite", kPaper));
    }
  }

  // The pigment, one grid at a time, each freed before the next is read:
  // the amounts first, then each channel into the voxels they made.
  {
    auto pigment = read_grid<FloatGrid>(file, path, kPigment, "float");
    check_inside(*pigment, whole, path);
    for (auto it = pigment->cbeginValueOn(); it; ++it) {
      const float amount = *it;
      if (!(amount >= 0.f && amount <= 1.f))
        bad_file(path, fmt::format("grid 'pigment' has amount {} at {}; amounts are in [0, 1]", amount,
                                   it.getCoord().asVec3i().str()));
      if (!it.isVoxelValue())
        bad_file(path, "grid 'pigment' has active tiles; Pencilvox writes voxels only");
      const Coord ijk = it.getCoord();
      PigmentVoxel v;
      v.amount = amount;
      c.set_pigment(ijk.x(), ijk.y(), ijk.z(), v);
    }
  }
  // K and S only ever travel with pigment: optics where there is no pigment
  // would be dropped on the floor, so they are an error, not a detail.
  auto read_channel = [&](const auto& grid, auto&& put) {
    for (auto it = grid.cbeginValueOn(); it; ++it) {
      const Coord ijk = it.getCoord();
      if (!c.contains(ijk.x(), ijk.y()) || ijk.z() < 0 || ijk.z() >= c.size_z() ||
          c.pigment(ijk.x(), ijk.y(), ijk.z()).amount == 0.f)
        bad_file(path, fmt::format("grid '{}' has a value at {} where there is no pigment", grid.getName(),
                                   ijk.asVec3i().str()));
      PigmentVoxel v = c.pigment(ijk.x(), ijk.y(), ijk.z());
      put(v, *it, ijk);
      c.set_pigment(ijk.x(), ijk.y(), ijk.z(), v);
    }
  };
  auto optics_ok = [&](const openvdb::Vec3s& x, const Coord& ijk) {
    for (int ch = 0; ch < 3; ++ch)
      if (!std::isfinite(x[ch]) || x[ch] < 0.f)
        bad_file(path, fmt::format("grids 'pigment_k'/'pigment_s' have a negative or non-finite value at {}",
                                   ijk.asVec3i().str()));
  };
  read_channel(*read_grid<Vec3SGrid>(file, path, kPigmentK, "vec3s"),
               [&](PigmentVoxel& v, const openvdb::Vec3s& k, const Coord& ijk) {
                 optics_ok(k, ijk);
                 v.k = {k[0], k[1], k[2]};
               });
  read_channel(*read_grid<Vec3SGrid>(file, path, kPigmentS, "vec3s"),
               [&](PigmentVoxel& v, const openvdb::Vec3s& x, const Coord& ijk) {
                 optics_ok(x, ijk);
                 v.s = {x[0], x[1], x[2]};
               });
  // Both are amount x a share in [0, 1], so at most the amount (give or
  // take the rounding of the sums that made them).
  auto share_ok = [&](const char* name, float value, float amount, const Coord& ijk) {
    if (!(value >= 0.f && value <= amount * (1.f + 1e-4f)))
      bad_file(path, fmt::format("grid '{}' has {} at {}, outside [0, pigment amount {}]", name, value,
                                 ijk.asVec3i().str(), amount));
  };
  if (header.version <= 2) {  // the medium; format 3 draws it again from the document
    read_channel(*read_grid<FloatGrid>(file, path, kPigmentSoluble, "float"),
                 [&](PigmentVoxel& v, float x, const Coord& ijk) {
                   share_ok(kPigmentSoluble, x, v.amount, ijk);
                   v.soluble = x;
                 });
    read_channel(*read_grid<FloatGrid>(file, path, kPigmentBinder, "float"),
                 [&](PigmentVoxel& v, float x, const Coord& ijk) {
                   share_ok(kPigmentBinder, x, v.amount, ijk);
                   v.binder = x;
                 });
  }
  if (stored_paper.size() != 0) check_regenerated_paper(c, stored_paper.data(), path);
  c.rebuild_height();
  return std::move(*d);
}

void check_drawing_vdb(const std::string& path) {
  init_openvdb();
  const VdbArchive file(path);
  const CanvasHeader header = read_header(file, path);
  find_format_grids(file, path, header.version);
}

std::vector<GridSummary> list_grids(const std::string& path) {
  init_openvdb();
  std::vector<GridSummary> out;
  const VdbArchive file(path);
  for (const auto& g : file.grids()) out.push_back({g.name, g.value_type, g.active_voxels});
  return out;
}

std::pair<std::size_t, std::size_t> vdb_leaf_bytes() {
  const FloatGrid::TreeType::LeafNodeType f(Coord(0), 0.f, true);
  const Vec3SGrid::TreeType::LeafNodeType v(Coord(0), openvdb::Vec3s(0.f), true);
  return {static_cast<std::size_t>(f.memUsage()), static_cast<std::size_t>(v.memUsage())};
}

}  // namespace pencilvox
