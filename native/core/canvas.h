// SPDX-License-Identifier: GPL-3.0-or-later
/// @file canvas.h
/// @brief The voxel state of one drawing: paper, pigment and the height field.
///
/// Axes and units are those of ARCHITECTURE section 2: voxel (i, j, k) covers
/// [i, i+1) x [j, j+1) x [k, k+1), x and y on the sheet, z up, the paper in
/// 0 <= k < paper_depth. Paper (pulp, talc) is dense over the paper layers,
/// packed in 3 bytes a voxel (core/packed_paper.h) and stored column by
/// column, x slowest and z fastest: index (i*ny + j)*depth + k, OpenVDB's
/// Dense LayoutZYX and a C-ordered numpy array [x, y, z]. Pigment lives
/// only where something was drawn, in tiles of kTile x kTile columns, each
/// over only the layers its pigment spans (a window that grows as pigment
/// reaches past it): pigment sits in a few layers near the surface (on hatched table1-1 paper 1.8 voxels per
/// drawn column, a tile's window 4.7 layers), so memory grows with what is
/// drawn, not with the sheet or with the tallest stack anywhere on it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/large_buffer.h"
#include "core/packed_paper.h"

namespace pencilvox {

/// An RGB triple of Kubelka-Munk coefficients (or amounts of them).
struct Rgb {
  float r = 0.f, g = 0.f, b = 0.f;
  Rgb& operator+=(const Rgb& o) { r += o.r; g += o.g; b += o.b; return *this; }
  Rgb& operator-=(const Rgb& o) { r -= o.r; g -= o.g; b -= o.b; return *this; }
  friend Rgb operator*(const Rgb& a, float s) { return {a.r * s, a.g * s, a.b * s}; }
  friend bool operator==(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
};

/// One voxel's pigment: amount (volume fraction) and, extensively, its optics
/// and the lead's medium. Extensive channels make mixing exact: moving a
/// fraction f of a voxel moves f of every channel, and pigments of different
/// pencils in one voxel add.
struct PigmentVoxel {
  float amount = 0.f;
  Rgb k;               ///< sum of amount x K
  Rgb s;               ///< sum of amount x S
  float soluble = 0.f; ///< sum of amount x the pencil's water solubility
  float binder = 0.f;  ///< sum of amount x the pencil's binder
  /// Every channel times f: a fraction of this pigment.
  PigmentVoxel scaled(float f) const { return {amount * f, k * f, s * f, soluble * f, binder * f}; }
  PigmentVoxel& operator+=(const PigmentVoxel& o) {
    amount += o.amount, k += o.k, s += o.s, soluble += o.soluble, binder += o.binder;
    return *this;
  }
  PigmentVoxel& operator-=(const PigmentVoxel& o) {
    amount -= o.amount, k -= o.k, s -= o.s, soluble -= o.soluble, binder -= o.binder;
    return *this;
  }
};

struct CanvasShape {
  int size_x = 0, size_y = 0;
  int paper_depth = 0;  ///< layers that hold paper
  int size_z = 0;       ///< all layers, paper_depth plus headroom for pigment
  float voxel_size_mm = 0.02f;
  float solid_threshold = 0.5f;
};

class Canvas {
 public:
  static constexpr int kTile = 16;  ///< pigment tile edge, in columns
  /// Largest canvas height the 16-bit height field can describe.
  static constexpr int kMaxSizeZ = 65535;

  /// Allocates an empty canvas (air everywhere). Throws InputError when the
  /// shape is not valid.
  explicit Canvas(const CanvasShape& shape);
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  Canvas(Canvas&&) noexcept;
  Canvas& operator=(Canvas&&) noexcept;
  ~Canvas();

  /// Bytes that a canvas of this shape needs before any pigment is drawn.
  static std::size_t estimate_bytes(const CanvasShape& shape);

  const CanvasShape& shape() const { return shape_; }
  int size_x() const { return shape_.size_x; }
  int size_y() const { return shape_.size_y; }
  int size_z() const { return shape_.size_z; }
  int paper_depth() const { return shape_.paper_depth; }
  float solid_threshold() const { return shape_.solid_threshold; }
  bool contains(int i, int j) const { return i >= 0 && j >= 0 && i < size_x() && j < size_y(); }

  // ---- paper (dense over the paper layers, 3 bytes a voxel) -----------------
  std::size_t paper_index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * size_y() + j) * paper_depth() + k;
  }
  std::size_t paper_voxel_count() const { return paper_voxels_; }
  /// Pulp and talc of voxel n (paper_index) of the paper layers.
  void paper_voxel(std::size_t n, float& pulp, float& talc) const {
    unpack_paper(paper_.data() + kPackedPaperBytes * n, pulp, talc);
  }
  /// Pulp + talc of voxel n (paper_index): its paper's occupancy.
  float paper_occupancy(std::size_t n) const { return paper_occupancy_at(paper_.data() + kPackedPaperBytes * n); }
  float pulp(int i, int j, int k) const {
    float p = 0.f, t = 0.f;
    if (k < paper_depth()) paper_voxel(paper_index(i, j, k), p, t);
    return p;
  }
  float talc(int i, int j, int k) const {
    float p = 0.f, t = 0.f;
    if (k < paper_depth()) paper_voxel(paper_index(i, j, k), p, t);
    return t;
  }
  /// The packed paper, kPackedPaperBytes x paper_voxel_count() bytes: the
  /// same bytes, the same paper.
  const unsigned char* packed_paper() const { return paper_.data(); }
  std::size_t packed_paper_bytes() const { return kPackedPaperBytes * paper_voxels_; }
  /// Sets voxel `n` (paper_index) of the paper layers to pulp p and talc t
  /// steps of kPaperStep (core/packed_paper.h), p + t <= kPaperSteps.
  void set_paper_steps(std::size_t n, int p, int t) { pack_paper(paper_.data() + kPackedPaperBytes * n, p, t); }
  /// Sets a voxel of the paper layers to densities on the grid of
  /// kPaperStep with pulp + talc <= 1; std::invalid_argument otherwise.
  void set_paper(int i, int j, int k, float pulp, float talc);

  // ---- pigment (sparse tiles) ----------------------------------------------
  PigmentVoxel pigment(int i, int j, int k) const;
  /// One column's pigment over its tile's window of layers [z_begin, z_end),
  /// as contiguous arrays indexed from z_begin (amount[k - z_begin],
  /// k[3 (k - z_begin) + c], ...), or all null when nothing was ever drawn
  /// in its tile. Outside the window there is no pigment. Valid until the
  /// next write to the tile.
  struct PigmentColumn {
    const float* amount = nullptr;
    const float* k = nullptr;
    const float* s = nullptr;
    const float* soluble = nullptr;
    const float* binder = nullptr;
    int z_begin = 0, z_end = 0;
    /// The amount at layer k, 0 outside the window.
    float amount_at(int layer) const { return layer >= z_begin && layer < z_end ? amount[layer - z_begin] : 0.f; }
    /// The whole voxel at a layer inside the window.
    PigmentVoxel voxel(int layer) const {
      const std::size_t n = static_cast<std::size_t>(layer - z_begin);
      return {amount[n], {k[3 * n], k[3 * n + 1], k[3 * n + 2]}, {s[3 * n], s[3 * n + 1], s[3 * n + 2]},
              soluble[n], binder[n]};
    }
  };
  PigmentColumn pigment_column(int i, int j) const;
  /// Adds to one voxel's pigment. The caller keeps occupancy <= 1.
  void add_pigment(int i, int j, int k, const PigmentVoxel& add);
  /// Replaces one voxel's pigment.
  void set_pigment(int i, int j, int k, const PigmentVoxel& value);
  /// Grows the canvas in z (never shrinks); pigment above is air. Tiles
  /// keep their own windows: growing the canvas moves no pigment.
  void ensure_size_z(int size_z);
  /// Visits every allocated pigment voxel with a non-zero amount, tile by tile
  /// in a fixed order: f(i, j, k, const PigmentVoxel&).
  template <class F>
  void for_each_pigment(F&& f) const;
  /// The allocated pigment tiles, as slots in the order for_each_pigment
  /// visits them. A tile holds kTile x kTile whole columns, its corner at
  /// multiples of kTile.
  std::vector<std::size_t> pigment_tile_slots() const;
  /// for_each_pigment over one tile of pigment_tile_slots(). Tiles share no
  /// voxel, so different tiles may be walked concurrently.
  template <class F>
  void for_each_pigment_in_tile(std::size_t slot, F&& f) const;
  /// The slot of the tile holding column (i, j) (allocated or not).
  std::size_t tile_slot(int i, int j) const {
    return static_cast<std::size_t>(j / kTile) * tiles_x_ + i / kTile;
  }
  /// Changes whenever the tile's pigment may have changed (0: no tile).
  /// With identity(), lets an exporter reuse what it made of a tile that
  /// did not change since (io: PigmentFileWriter).
  std::uint64_t tile_version(std::size_t slot) const;
  /// Unique to this canvas in the process (kept when moved).
  std::uint64_t identity() const { return identity_; }
  /// Sum of all pigment amounts, accumulated in double in a fixed order.
  double total_pigment() const;
  std::size_t allocated_tiles() const;
  /// Bytes the pigment tiles hold (their windows' voxels).
  std::size_t pigment_bytes() const;

  // ---- occupancy and the height field --------------------------------------
  float occupancy(int i, int j, int k) const;
  bool solid(int i, int j, int k) const { return occupancy(i, j, k) >= solid_threshold(); }
  /// h(x, y) = 1 + the highest solid k of the column, or 0 (ARCHITECTURE 2).
  int height(int i, int j) const { return height_[static_cast<std::size_t>(j) * size_x() + i]; }
  /// Row-major height field, index j * size_x + i.
  const std::uint16_t* height_data() const { return height_.data(); }
  void update_height(int i, int j);
  /// Recomputes every column, in parallel.
  void rebuild_height();

 private:
  struct Tile;
  Tile* tile(int i, int j) const;
  /// The tile of column (i, j), made or its window grown to hold layer k.
  Tile& tile_for_write(int i, int j, int k);

  CanvasShape shape_;
  LargeArray<unsigned char> paper_;  ///< kPackedPaperBytes a voxel (core/packed_paper.h)
  std::size_t paper_voxels_ = 0;
  LargeArray<std::uint16_t> height_;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<std::unique_ptr<Tile>> tiles_;
  std::uint64_t identity_ = 0;
  std::uint64_t pigment_writes_ = 0;  ///< the source of tile versions
};

/// Tile storage over the layers [z0, z0 + layers): columns in x-major order
/// (like the paper), z fastest; K and S interleaved RGB per voxel.
struct Canvas::Tile {
  static constexpr std::size_t kChannels = 9;  ///< floats per voxel: amount, K, S, soluble, binder
  int z0 = 0, layers = 0;
  std::uint64_t version = 0;           ///< the canvas's write count at the last write
  std::vector<float> amount;           ///< kTile * kTile * layers
  std::vector<float> k, s;             ///< 3 * kTile * kTile * layers
  std::vector<float> soluble, binder;  ///< kTile * kTile * layers
  Tile(int first, int count)
      : z0(first), layers(count), amount(std::size_t(kTile) * kTile * count, 0.f),
        k(3 * amount.size(), 0.f), s(3 * amount.size(), 0.f),
        soluble(amount.size(), 0.f), binder(amount.size(), 0.f) {}
  int z_end() const { return z0 + layers; }
  bool holds(int kk) const { return kk >= z0 && kk < z_end(); }
  PigmentVoxel get(std::size_t n) const {
    return {amount[n], {k[3 * n], k[3 * n + 1], k[3 * n + 2]}, {s[3 * n], s[3 * n + 1], s[3 * n + 2]},
            soluble[n], binder[n]};
  }
  void put(std::size_t n, const PigmentVoxel& v) {
    amount[n] = v.amount;
    k[3 * n] = v.k.r, k[3 * n + 1] = v.k.g, k[3 * n + 2] = v.k.b;
    s[3 * n] = v.s.r, s[3 * n + 1] = v.s.g, s[3 * n + 2] = v.s.b;
    soluble[n] = v.soluble, binder[n] = v.binder;
  }
  /// Index of layer kk (absolute, inside the window) of local column (li, lj).
  std::size_t index(int li, int lj, int kk) const {
    return (static_cast<std::size_t>(li) * kTile + lj) * layers + (kk - z0);
  }
};

template <class F>
void Canvas::for_each_pigment_in_tile(std::size_t slot, F&& f) const {
  const Tile* t = tiles_[slot].get();
  if (!t) return;
  const int ti = static_cast<int>(slot % static_cast<std::size_t>(tiles_x_));
  const int tj = static_cast<int>(slot / static_cast<std::size_t>(tiles_x_));
  for (int li = 0; li < kTile; ++li) {
    const int i = ti * kTile + li;
    if (i >= size_x()) break;
    for (int lj = 0; lj < kTile; ++lj) {
      const int j = tj * kTile + lj;
      if (j >= size_y()) break;
      for (int kk = t->z0; kk < t->z_end(); ++kk) {
        const std::size_t n = t->index(li, lj, kk);
        if (t->amount[n] == 0.f) continue;
        f(i, j, kk, t->get(n));
      }
    }
  }
}

template <class F>
void Canvas::for_each_pigment(F&& f) const {
  for (std::size_t slot = 0; slot < tiles_.size(); ++slot) for_each_pigment_in_tile(slot, f);
}

}  // namespace pencilvox
