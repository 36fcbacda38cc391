// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/canvas.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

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
  const std::size_t columns = static_cast<std::size_t>(shape.size_x) * shape.size_y;
  pulp_ = LargeArray<float>(columns * shape.paper_depth);
  talc_ = LargeArray<float>(columns * shape.paper_depth);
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
  return columns * (2 * sizeof(float) * std::max(s.paper_depth, 0) + sizeof(std::uint16_t)) + tiles;
}

Canvas::Tile* Canvas::tile(int i, int j) const { return tiles_[tile_slot(i, j)].get(); }

Canvas::Tile& Canvas::tile_for_write(int i, int j) {
  auto& slot = tiles_[tile_slot(i, j)];
  if (!slot) slot = std::make_unique<Tile>(size_z());
  return *slot;
}

PigmentVoxel Canvas::pigment(int i, int j, int k) const {
  const Tile* t = tile(i, j);
  if (!t || k < 0 || k >= t->size_z) return {};
  return t->get(t->index(i % kTile, j % kTile, k));
}

Canvas::PigmentColumn Canvas::pigment_column(int i, int j) const {
  const Tile* t = tile(i, j);
  if (!t) return {};
  const std::size_t n = t->index(i % kTile, j % kTile, 0);
  return {t->amount.data() + n, t->k.data() + 3 * n, t->s.data() + 3 * n,
          t->soluble.data() + n, t->binder.data() + n, t->size_z};
}

void Canvas::add_pigment(int i, int j, int k, const PigmentVoxel& add) {
  if (k >= size_z()) ensure_size_z(k + 1);
  Tile& t = tile_for_write(i, j);
  const std::size_t n = t.index(i % kTile, j % kTile, k);
  PigmentVoxel v = t.get(n);
  v += add;
  t.put(n, v);
}

void Canvas::set_pigment(int i, int j, int k, const PigmentVoxel& v) {
  if (k >= size_z()) ensure_size_z(k + 1);
  Tile& t = tile_for_write(i, j);
  t.put(t.index(i % kTile, j % kTile, k), v);
}

void Canvas::ensure_size_z(int nz) {
  if (nz <= size_z()) return;
  if (nz > kMaxSizeZ)
    throw InputError(fmt::format("canvas would grow to {} layers, more than the {} supported", nz, kMaxSizeZ));
  // Grow in steps so a stack of deposits does not re-layout every tile each time.
  const int grown = std::min(kMaxSizeZ, std::max(nz, size_z() + std::max(4, size_z() / 4)));
  for (auto& slot : tiles_) {
    if (!slot) continue;
    auto bigger = std::make_unique<Tile>(grown);
    for (int li = 0; li < kTile; ++li)
      for (int lj = 0; lj < kTile; ++lj)
        for (int kk = 0; kk < slot->size_z; ++kk) {
          bigger->put(bigger->index(li, lj, kk), slot->get(slot->index(li, lj, kk)));
        }
    slot = std::move(bigger);
  }
  shape_.size_z = grown;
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

std::size_t Canvas::allocated_tiles() const {
  std::size_t n = 0;
  for (const auto& t : tiles_) n += t != nullptr;
  return n;
}

float Canvas::occupancy(int i, int j, int k) const {
  // Always (pulp + talc) + pigment, in this order, wherever occupancy is
  // summed (height field, density grid), so the solid test agrees bit for bit.
  float o = 0.f;
  if (k < paper_depth()) {
    const std::size_t n = paper_index(i, j, k);
    o = pulp_[n] + talc_[n];
  }
  return o + pigment(i, j, k).amount;
}

void Canvas::update_height(int i, int j) {
  int h = 0;
  const Tile* t = tile(i, j);
  const float threshold = solid_threshold();
  const float* pulp = pulp_.data() + paper_index(i, j, 0);
  const float* talc = talc_.data() + paper_index(i, j, 0);
  if (!t) {
    // Paper only: the common case, straight from the dense arrays.
    for (int k = paper_depth() - 1; k >= 0; --k)
      if (pulp[k] + talc[k] >= threshold) {
        h = k + 1;
        break;
      }
  } else {
    const float* amount = t->amount.data() + t->index(i % kTile, j % kTile, 0);
    for (int k = t->size_z - 1; k >= 0; --k) {
      const float o = amount[k] + (k < paper_depth() ? pulp[k] + talc[k] : 0.f);
      if (o >= threshold) {
        h = k + 1;
        break;
      }
    }
  }
  height_[static_cast<std::size_t>(j) * size_x() + i] = static_cast<std::uint16_t>(h);
}

void Canvas::rebuild_height() {
  tbb::parallel_for(tbb::blocked_range<int>(0, size_y()), [&](const tbb::blocked_range<int>& r) {
    for (int j = r.begin(); j < r.end(); ++j)
      for (int i = 0; i < size_x(); ++i) update_height(i, j);
  });
}

}  // namespace pencilvox
