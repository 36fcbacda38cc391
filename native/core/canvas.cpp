// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/canvas.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "core/error.h"

namespace pencilvox {

namespace {
void check_shape(const CanvasShape& s) {
  if (s.size_x < 1 || s.size_y < 1)
    throw InputError(fmt::format("canvas size must be at least 1 x 1, got {} x {}", s.size_x, s.size_y));
  if (s.paper_depth < 1) throw InputError(fmt::format("paper depth must be >= 1, got {}", s.paper_depth));
  if (s.size_z < s.paper_depth || s.size_z > Canvas::kMaxSizeZ)
    throw InputError(fmt::format("canvas height must be in [{}, {}], got {}", s.paper_depth, Canvas::kMaxSizeZ, s.size_z));
  if (!(s.voxel_size_mm > 0.f) || !std::isfinite(s.voxel_size_mm))
    throw InputError(fmt::format("voxel size must be > 0, got {}", s.voxel_size_mm));
  if (!(s.solid_threshold > 0.f && s.solid_threshold <= 1.f))
    throw InputError(fmt::format("solid threshold must be in (0, 1], got {}", s.solid_threshold));
}
}  // namespace

Canvas::Canvas(const CanvasShape& shape) : shape_(shape) {
  check_shape(shape);
  static std::atomic<std::uint64_t> canvases{0};
  identity_ = ++canvases;
  const std::size_t columns = static_cast<std::size_t>(shape.size_x) * shape.size_y;
  paper_voxels_ = columns * shape.paper_depth;
  paper_ = LargeArray<unsigned char>(kPackedPaperBytes * paper_voxels_ + kPackedPaperPadding);  // zero: no paper
  height_ = LargeArray<std::uint16_t>(columns);
  tiles_x_ = (shape.size_x + kTile - 1) / kTile;
  tiles_y_ = (shape.size_y + kTile - 1) / kTile;
  tiles_.resize(static_cast<std::size_t>(tiles_x_) * tiles_y_);
}

Canvas::Canvas(Canvas&&) noexcept = default;
Canvas& Canvas::operator=(Canvas&&) noexcept = default;
Canvas::~Canvas() = default;

std::size_t Canvas::estimate_bytes(const CanvasShape& s) {
  const std::size_t columns = static_cast<std::size_t>(std::max(s.size_x, 0)) * std::max(s.size_y, 0);
  const std::size_t tiles = (columns / (kTile * kTile) + 1) * sizeof(void*);
  return columns * (kPackedPaperBytes * std::size_t(std::max(s.paper_depth, 0)) + sizeof(std::uint16_t)) + tiles;
}

void Canvas::set_paper(int i, int j, int k, float pulp, float talc) {
  int p = 0, t = 0;
  if (!contains(i, j) || k < 0 || k >= paper_depth() || !paper_steps(pulp, p) || !paper_steps(talc, t) ||
      p + t > kPaperSteps)
    throw std::invalid_argument(fmt::format("set_paper({}, {}, {}): pulp {} and talc {} are not densities on the "
                                            "paper's grid of 1/{} with a sum of at most 1, or the voxel is not paper",
                                            i, j, k, pulp, talc, kPaperSteps));
  set_paper_steps(paper_index(i, j, k), p, t);
}

Canvas::Tile* Canvas::tile(int i, int j) const { return tiles_[tile_slot(i, j)].get(); }

namespace {
// Slack a window gets when it grows: stacks grow upward a layer at a time
// (attach) and deposits in valleys reach a layer or two down, so a little
// room each way saves re-laying a tile at nearly every new layer.
constexpr int kGrowUp = 2, kGrowDown = 1;
}  // namespace

Canvas::Tile& Canvas::tile_for_write(int i, int j, int k) {
  auto& slot = tiles_[tile_slot(i, j)];
  if (!slot) {
    const int z0 = std::max(0, k - kGrowDown);
    slot = std::make_unique<Tile>(z0, k + 1 + kGrowUp - z0);
  } else if (!slot->holds(k)) {
    const int z0 = k < slot->z0 ? std::max(0, k - kGrowDown) : slot->z0;
    const int z1 = k >= slot->z_end() ? k + 1 + kGrowUp : slot->z_end();
    auto bigger = std::make_unique<Tile>(z0, z1 - z0);
    for (int li = 0; li < kTile; ++li)
      for (int lj = 0; lj < kTile; ++lj) {
        const std::size_t from = slot->index(li, lj, slot->z0), to = bigger->index(li, lj, slot->z0);
        const std::size_t n = static_cast<std::size_t>(slot->layers);
        std::copy_n(slot->amount.data() + from, n, bigger->amount.data() + to);
        std::copy_n(slot->k.data() + 3 * from, 3 * n, bigger->k.data() + 3 * to);
        std::copy_n(slot->s.data() + 3 * from, 3 * n, bigger->s.data() + 3 * to);
        std::copy_n(slot->soluble.data() + from, n, bigger->soluble.data() + to);
        std::copy_n(slot->binder.data() + from, n, bigger->binder.data() + to);
      }
    slot = std::move(bigger);
  }
  slot->version = ++pigment_writes_;
  return *slot;
}

std::uint64_t Canvas::tile_version(std::size_t slot) const {
  return slot < tiles_.size() && tiles_[slot] ? tiles_[slot]->version : 0;
}

PigmentVoxel Canvas::pigment(int i, int j, int k) const {
  const Tile* t = tile(i, j);
  if (!t || !t->holds(k)) return {};
  return t->get(t->index(i % kTile, j % kTile, k));
}

Canvas::PigmentColumn Canvas::pigment_column(int i, int j) const {
  const Tile* t = tile(i, j);
  if (!t) return {};
  const std::size_t n = t->index(i % kTile, j % kTile, t->z0);
  return {t->amount.data() + n, t->k.data() + 3 * n, t->s.data() + 3 * n,
          t->soluble.data() + n, t->binder.data() + n, t->z0, t->z_end()};
}

void Canvas::add_pigment(int i, int j, int k, const PigmentVoxel& add) {
  if (k >= size_z()) ensure_size_z(k + 1);
  Tile& t = tile_for_write(i, j, k);
  const std::size_t n = t.index(i % kTile, j % kTile, k);
  PigmentVoxel v = t.get(n);
  v += add;
  t.put(n, v);
}

void Canvas::set_pigment(int i, int j, int k, const PigmentVoxel& v) {
  if (k >= size_z()) ensure_size_z(k + 1);
  Tile* t = tile(i, j);
  // Emptying a voxel no tile holds changes nothing: no tile for it.
  if (v.amount == 0.f && v.soluble == 0.f && v.binder == 0.f && v.k == Rgb{} && v.s == Rgb{} && (!t || !t->holds(k)))
    return;
  Tile& w = tile_for_write(i, j, k);
  w.put(w.index(i % kTile, j % kTile, k), v);
}

void Canvas::ensure_size_z(int nz) {
  if (nz <= size_z()) return;
  if (nz > kMaxSizeZ)
    throw InputError(fmt::format("canvas would grow to {} layers, more than the {} supported", nz, kMaxSizeZ));
  // Grown in steps, as files record it (pencilvox_size_z); tiles hold their own windows.
  shape_.size_z = std::min(kMaxSizeZ, std::max(nz, size_z() + std::max(4, size_z() / 4)));
}

double Canvas::total_pigment() const {
  double sum = 0.0;
  for (const auto& t : tiles_)
    if (t)
      for (float a : t->amount) sum += a;
  return sum;
}

std::vector<std::size_t> Canvas::pigment_tile_slots() const {
  std::vector<std::size_t> slots;
  for (std::size_t n = 0; n < tiles_.size(); ++n)
    if (tiles_[n]) slots.push_back(n);
  return slots;
}

std::size_t Canvas::pigment_bytes() const {
  std::size_t bytes = 0;
  for (const auto& t : tiles_)
    if (t) bytes += sizeof(Tile) + Tile::kChannels * sizeof(float) * t->amount.size();
  return bytes;
}

std::size_t Canvas::allocated_tiles() const {
  std::size_t n = 0;
  for (const auto& t : tiles_) n += t != nullptr;
  return n;
}

float Canvas::occupancy(int i, int j, int k) const {
  // Always (pulp + talc) + pigment, in this order, wherever occupancy is
  // summed (height field, density grid), so the solid test agrees bit for bit.
  float o = 0.f;
  if (k < paper_depth()) o = paper_occupancy(paper_index(i, j, k));
  return o + pigment(i, j, k).amount;
}

void Canvas::update_height(int i, int j) {
  int h = 0;
  const Tile* t = tile(i, j);
  const float threshold = solid_threshold();
  const std::size_t paper = paper_index(i, j, 0);
  if (!t) {
    // Paper only: the common case, straight from the packed column.
    for (int k = paper_depth() - 1; k >= 0; --k)
      if (paper_occupancy(paper + k) >= threshold) {
        h = k + 1;
        break;
      }
  } else {
    const float* amount = t->amount.data() + t->index(i % kTile, j % kTile, t->z0);
    for (int k = std::max(t->z_end(), paper_depth()) - 1; k >= 0; --k) {
      const float o = (t->holds(k) ? amount[k - t->z0] : 0.f) + (k < paper_depth() ? paper_occupancy(paper + k) : 0.f);
      if (o >= threshold) {
        h = k + 1;
        break;
      }
    }
  }
  height_[static_cast<std::size_t>(j) * size_x() + i] = static_cast<std::uint16_t>(h);
}

void Canvas::rebuild_height() {
  // x outermost: the packed paper is x-major, so each task reads it in order.
  tbb::parallel_for(tbb::blocked_range<int>(0, size_x()), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i)
      for (int j = 0; j < size_y(); ++j) update_height(i, j);
  });
}

}  // namespace pencilvox
