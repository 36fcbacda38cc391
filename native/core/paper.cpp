// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/paper.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/error.h"
#include "core/rng.h"

namespace pencilvox {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kStripe = 32;         // columns of x per parallel work item
constexpr float kKnotStep = 16.f;   // voxels between profile knots along a rod
constexpr float kNoCut = 1e3f;      // cut offset meaning "face intact"

/// A fiber or a fibril: a straight axis with a radius, sideways wander and
/// face cut that vary along it, given at knots kKnotStep apart.
struct Rod {
  float cx, cy, cz;         // centre
  float ux, uy;             // unit axis direction in the sheet plane
  float slope;              // dz per voxel along the axis
  float half_length;
  float density;
  float cut_cos, cut_sin;   // normal of the cut face in the (sideways, up) cross-section
  float reach;              // max radius + max |wander|: bounding distance from the axis
  std::uint32_t first_knot; // into knots, 3 floats each (radius, wander, cut offset / radius)
  std::uint32_t knot_count;
};

struct Disk {
  float cx, cy, cz, radius, thickness, density;
};

/// One primitive drawn into one stripe, at one wrap-around shift.
struct Placement {
  std::uint32_t index;
  float shift_x, shift_y;
};

float spread(Rng& rng, double mean, double rel) {
  return static_cast<float>(mean * (1.0 + rel * rng.uniform(-1.0, 1.0)));
}

/// The shifts by multiples of the sheet size at which [lo, hi] meets [0, n).
template <class F>
void for_each_wrap(float lo, float hi, int n, F&& f) {
  const int first = static_cast<int>(std::floor(lo / n));
  const int last = static_cast<int>(std::floor(hi / n));
  for (int a = first; a <= last; ++a) f(-static_cast<float>(a) * n);
}

class PaperBuilder {
 public:
  /// With unit_density, every primitive is drawn with density 1 and the sums
  /// are left unclamped, so each voxel holds the volume of the primitives
  /// that cover it (draw_primitive_volumes).
  PaperBuilder(Canvas* canvas, const PaperParams& p, std::uint64_t seed, bool unit_density = false)
      : canvas_(canvas), p_(p), seed_(seed), unit_density_(unit_density), layers_(canvas ? canvas->paper_depth() : 0) {}

  /// Makes the primitives without drawing them: for measures.
  void make_primitives() {
    make_fibers();
    make_disks();
  }

  /// The z-range [lo, hi) that holds every primitive whole.
  std::pair<float, float> z_extent() const {
    float lo = 0.f, hi = float(p_.depth);
    for (const Rod& rod : rods_) {
      const float e = std::fabs(rod.slope) * rod.half_length + rod.reach;
      lo = std::min(lo, rod.cz - e), hi = std::max(hi, rod.cz + e);
    }
    for (const Disk& d : disks_) lo = std::min(lo, d.cz - 0.5f * d.thickness), hi = std::max(hi, d.cz + 0.5f * d.thickness);
    return {lo, hi};
  }

  /// Raises every primitive by dz, so a scratch volume deeper than the sheet
  /// holds them whole.
  void lift(float dz) {
    for (Rod& rod : rods_) rod.cz += dz;
    for (Disk& d : disks_) d.cz += dz;
  }

  /// Draws the primitives made (and lifted) into the canvas with unit
  /// density and sums the two grids.
  GeneratedVolumes draw_volumes(ProgressSink& progress) {
    bin_primitives();
    rasterize(progress);
    GeneratedVolumes v;
    v.pulp = ordered_sum(canvas_->pulp_data(), canvas_->paper_voxel_count());
    v.talc = ordered_sum(canvas_->talc_data(), canvas_->paper_voxel_count());
    return v;
  }

  /// The primitives' own volumes, integrated along each rod: the cross-section
  /// is the constricted circle less the defaced segment; wander and tilt shear
  /// it without changing its area. Disks are pi R^2 t.
  GeneratedVolumes integrate_volumes() const {
    std::vector<double> per_rod(rods_.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rods_.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t n = r.begin(); n < r.end(); ++n) per_rod[n] = rod_volume(rods_[n]);
    });
    GeneratedVolumes v;
    for (double x : per_rod) v.pulp += x;  // in index order: the same sum whatever the threads
    for (const Disk& d : disks_) v.talc += kPi * double(d.radius) * d.radius * d.thickness;
    return v;
  }

  PaperStats run(ProgressSink& progress) {
    progress.begin("paper");
    make_fibers();
    make_disks();
    bin_primitives();
    rasterize(progress);
    combine();
    canvas_->rebuild_height();
    progress.end();
    PaperStats s;
    s.fibers = p_.pulp.count;
    s.fibrils = static_cast<std::int64_t>(rods_.size()) - p_.pulp.count;
    s.disks = static_cast<std::int64_t>(disks_.size());
    return s;
  }

 private:
  // ---- primitives -----------------------------------------------------------
  void make_fibers() {
    const PulpParams& pp = p_.pulp;
    const std::size_t n = static_cast<std::size_t>(pp.count);
    // Each fiber's stream is its own; fibrils come from a second stream of the
    // same index, so the list is built in parallel and is still in index order.
    std::vector<std::vector<Rod>> per_fiber(n);
    std::vector<std::vector<float>> per_knots(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t f = r.begin(); f < r.end(); ++f) make_fiber(f, per_fiber[f], per_knots[f]);
    });
    // Fibers first (indices 0 .. count-1), then all fibrils.
    std::size_t total_knots = 0;
    for (auto& k : per_knots) total_knots += k.size();
    knots_.reserve(total_knots);
    rods_.reserve(n * 2);
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t f = 0; f < n; ++f) {
        const auto& rods = per_fiber[f];
        std::size_t knot_at = 0;
        for (std::size_t r = 0; r < rods.size(); ++r) {
          const std::size_t count = rods[r].knot_count * 3;
          if ((r == 0) == (pass == 0)) {
            Rod rod = rods[r];
            rod.first_knot = static_cast<std::uint32_t>(knots_.size() / 3);
            knots_.insert(knots_.end(), per_knots[f].begin() + knot_at, per_knots[f].begin() + knot_at + count);
            rods_.push_back(rod);
          }
          knot_at += count;
        }
      }
  }

  void make_fiber(std::size_t index, std::vector<Rod>& rods, std::vector<float>& knots) const {
    const PulpParams& pp = p_.pulp;
    Rng rng(seed_, Stream::Fiber, index);
    const double md = p_.machine_direction_deg * kPi / 180.0;
    const double angle = md + rng.normal() * pp.orientation_spread_deg * kPi / 180.0;
    Rod rod{};
    rod.cx = static_cast<float>(rng.uniform(0, p_.size_x));
    rod.cy = static_cast<float>(rng.uniform(0, p_.size_y));
    // Centres from half a radius below the sheet to half a radius below its
    // top: the sheet is densest at the back and thins out toward the drawing
    // surface, so the solid threshold cuts the top layers into relief.
    rod.cz = static_cast<float>(rng.uniform(-0.5 * pp.radius, p_.depth - 0.5 * pp.radius));
    rod.ux = static_cast<float>(std::cos(angle));
    rod.uy = static_cast<float>(std::sin(angle));
    rod.slope = static_cast<float>(std::tan(rng.normal() * pp.tilt_deg * kPi / 180.0));
    rod.half_length = 0.5f * spread(rng, pp.length, 0.3);
    rod.density = spread(rng, pp.density, pp.density_spread);
    if (unit_density_) rod.density = 1.f;  // after the draw: the same stream, the same geometry
    // Defacing cuts one face; most often the top or the bottom, as fibers
    // flatten when the sheet is pressed.
    const double face = rng.uniform() < 0.7 ? (rng.uniform() < 0.5 ? 0.5 : -0.5) * kPi + rng.normal() * 0.3
                                             : rng.uniform(0, 2 * kPi);
    rod.cut_cos = static_cast<float>(std::cos(face));
    rod.cut_sin = static_cast<float>(std::sin(face));
    const float r0 = spread(rng, pp.radius, 0.15);
    const int count = static_cast<int>(std::ceil(2 * rod.half_length / kKnotStep)) + 1;
    // Constriction: pinches of random depth at random knots over a mild
    // variation. Wander: a slow random walk sideways. Defacing: runs of knots
    // whose face is cut at a random depth.
    const float wander_step = static_cast<float>(0.2 * pp.radius);
    float wander = 0.f, max_wander = 0.f, max_radius = 0.f;
    bool cutting = rng.uniform() < pp.defacing;
    for (int k = 0; k < count; ++k) {
      float shrink = static_cast<float>(pp.constriction * 0.25 * rng.uniform());
      if (rng.uniform() < 0.25) shrink = static_cast<float>(pp.constriction * rng.uniform(0.5, 1.0));
      const float radius = r0 * (1.f - shrink);
      wander += wander_step * static_cast<float>(rng.uniform(-1, 1));
      // Runs of cut knots, so that on average `defacing` of the length is cut.
      if (rng.uniform() < 0.3) cutting = rng.uniform() < pp.defacing;
      const float cut = cutting ? static_cast<float>(rng.uniform(-0.2, 0.6)) : kNoCut;
      knots.push_back(radius);
      knots.push_back(wander);
      knots.push_back(cut);
      max_wander = std::max(max_wander, std::fabs(wander));
      max_radius = std::max(max_radius, radius);
    }
    rod.reach = max_radius + max_wander + 1.f;
    rod.knot_count = static_cast<std::uint32_t>(count);
    rods.push_back(rod);

    // Fringes: thin short fibrils leaving the fiber's surface at a steep angle.
    Rng frng(seed_, Stream::Fibril, index);
    const double expected = pp.fringe * 2 * rod.half_length;
    int fibrils = static_cast<int>(expected);
    if (frng.uniform() < expected - fibrils) ++fibrils;
    for (int f = 0; f < fibrils; ++f) {
      const double along = frng.uniform(-rod.half_length, rod.half_length);
      const double side = frng.uniform() < 0.5 ? -1.0 : 1.0;
      const double a = angle + side * frng.uniform(0.3, 1.3);
      const float len = static_cast<float>(frng.uniform(6.0, 3.0 * pp.radius + 6.0));
      Rod fib{};
      const double base_x = rod.cx + rod.ux * along - rod.uy * side * r0 * 0.8;
      const double base_y = rod.cy + rod.uy * along + rod.ux * side * r0 * 0.8;
      fib.ux = static_cast<float>(std::cos(a));
      fib.uy = static_cast<float>(std::sin(a));
      fib.half_length = 0.5f * len;
      fib.cx = static_cast<float>(base_x + fib.ux * fib.half_length);
      fib.cy = static_cast<float>(base_y + fib.uy * fib.half_length);
      fib.cz = static_cast<float>(rod.cz + rod.slope * along + frng.uniform(-0.5, 0.5) * r0);
      fib.slope = static_cast<float>(frng.uniform(-0.15, 0.15));
      fib.density = unit_density_ ? 1.f : rod.density * 1.5f;
      fib.cut_cos = 1.f;
      fib.cut_sin = 0.f;
      const float fr = static_cast<float>(std::max(0.5, pp.radius * frng.uniform(0.12, 0.25)));
      fib.reach = fr + 1.f;
      fib.knot_count = 2;
      for (int k = 0; k < 2; ++k) {
        knots.push_back(fr);
        knots.push_back(0.f);
        knots.push_back(kNoCut);
      }
      rods.push_back(fib);
    }
  }

  void make_disks() {
    const TalcParams& tp = p_.talc;
    disks_.resize(static_cast<std::size_t>(tp.count));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, disks_.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t d = r.begin(); d < r.end(); ++d) {
        Rng rng(seed_, Stream::Disk, d);
        Disk& disk = disks_[d];
        disk.cx = static_cast<float>(rng.uniform(0, p_.size_x));
        disk.cy = static_cast<float>(rng.uniform(0, p_.size_y));
        disk.cz = static_cast<float>(rng.uniform(0, p_.depth));
        disk.radius = spread(rng, tp.radius, tp.radius_spread);
        disk.thickness = spread(rng, tp.thickness, tp.thickness_spread);
        disk.density = spread(rng, tp.density, tp.density_spread);
        if (unit_density_) disk.density = 1.f;
      }
    });
  }

  /// The volume draw_rod draws for this rod, integrated in t (midpoint rule,
  /// steps of at most a quarter voxel) over its knot segments.
  double rod_volume(const Rod& rod) const {
    const float* knots = knots_.data() + std::size_t(rod.first_knot) * 3;
    const int segments = static_cast<int>(rod.knot_count) - 1;
    const double step = segments > 1 ? kKnotStep : 2.0 * rod.half_length;
    double volume = 0;
    for (int m = 0; m < segments; ++m) {
      const float* a = knots + 3 * m;
      const double t0 = m * step, t1 = std::min(2.0 * rod.half_length, (m + 1) * step);
      if (t1 <= t0) continue;
      const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) * 4)));
      const double dt = (t1 - t0) / n;
      for (int k = 0; k < n; ++k) {
        const double u = ((k + 0.5) * dt + t0 - m * step) / step;  // 0..1 between knots a and a + 3
        const double radius = a[0] + u * (a[3] - a[0]);
        const double cut = a[2] + u * (a[5] - a[2]);
        // draw_rod keeps e*cos + dz*sin <= cut * radius: the circle less
        // the segment beyond cut * radius from the axis.
        double kept = kPi;
        if (cut < 0.5 * kNoCut && cut < 1.0)
          kept = cut <= -1.0 ? 0.0 : std::acos(-cut) + cut * std::sqrt(1.0 - cut * cut);
        volume += kept * radius * radius * dt;
      }
    }
    return volume;
  }

  // ---- binning into stripes -------------------------------------------------
  void bin_primitives() {
    const int stripes = (p_.size_x + kStripe - 1) / kStripe;
    rod_bins_.assign(static_cast<std::size_t>(stripes), {});
    disk_bins_.assign(static_cast<std::size_t>(stripes), {});
    auto add = [&](auto& bins, std::uint32_t index, float x0, float x1, float y0, float y1) {
      for_each_wrap(x0, x1, p_.size_x, [&](float sx) {
        for_each_wrap(y0, y1, p_.size_y, [&](float sy) {
          const int s0 = std::max(0, static_cast<int>(std::floor((x0 + sx) / kStripe)));
          const int s1 = std::min(stripes - 1, static_cast<int>(std::floor((x1 + sx) / kStripe)));
          for (int s = s0; s <= s1; ++s) bins[static_cast<std::size_t>(s)].push_back({index, sx, sy});
        });
      });
    };
    for (std::uint32_t r = 0; r < rods_.size(); ++r) {
      const Rod& rod = rods_[r];
      const float ex = std::fabs(rod.ux) * rod.half_length + rod.reach;
      const float ey = std::fabs(rod.uy) * rod.half_length + rod.reach;
      add(rod_bins_, r, rod.cx - ex, rod.cx + ex, rod.cy - ey, rod.cy + ey);
    }
    for (std::uint32_t d = 0; d < disks_.size(); ++d) {
      const Disk& disk = disks_[d];
      const float e = disk.radius + 1.f;
      add(disk_bins_, d, disk.cx - e, disk.cx + e, disk.cy - e, disk.cy + e);
    }
  }

  // ---- scan conversion ------------------------------------------------------
  void rasterize(ProgressSink& progress) {
    // Every preset has 6 layers: with the depth known at compile time the
    // layer loop of each column visit unrolls into a few vector operations.
    if (layers_ == 6) rasterize_stripes<6>(progress);
    else rasterize_stripes<0>(progress);
  }

  /// Depth: the paper layers if fixed at compile time, 0 for p_.depth.
  template <int Depth>
  void rasterize_stripes(ProgressSink& progress) {
    const int stripes = static_cast<int>(rod_bins_.size());
    std::atomic<int> done{0};
    std::atomic<bool> cancelled{false};
    tbb::parallel_for(tbb::blocked_range<int>(0, stripes, 1), [&](const tbb::blocked_range<int>& range) {
      for (int s = range.begin(); s < range.end(); ++s) {
        if (cancelled.load()) return;
        const int i0 = s * kStripe, i1 = std::min(p_.size_x, i0 + kStripe);
        for (const Placement& pl : rod_bins_[static_cast<std::size_t>(s)])
          draw_rod<Depth>(rods_[pl.index], pl, i0, i1);
        for (const Placement& pl : disk_bins_[static_cast<std::size_t>(s)])
          draw_disk<Depth>(disks_[pl.index], pl, i0, i1);
        const int n = ++done;
        if (!progress.update(0.9 * n / stripes)) cancelled.store(true);
      }
    });
    if (cancelled.load()) throw Cancelled();
  }

  /// Adds density x overlap of [lo, hi) with each layer to one column.
  template <int Depth>
  void add_interval(float* column, float lo, float hi, float density) const {
#if defined(__SSE2__)
    // The sheets of every preset have 6 layers; GCC unrolls a fixed 6 into
    // scalar code, 35 % slower for the whole paper, so 6 layers are two
    // vectors by hand. Same operations per layer, so the same sums.
    if constexpr (Depth == 6) {
      const __m128 vlo = _mm_set1_ps(lo), vhi = _mm_set1_ps(hi), vd = _mm_set1_ps(density);
      const auto add = [&](float k) {  // layers k .. k+3
        const __m128 k0 = _mm_add_ps(_mm_set1_ps(k), _mm_setr_ps(0.f, 1.f, 2.f, 3.f));
        const __m128 k1 = _mm_add_ps(k0, _mm_set1_ps(1.f));
        const __m128 overlap = _mm_sub_ps(_mm_min_ps(k1, vhi), _mm_max_ps(k0, vlo));
        return _mm_mul_ps(vd, _mm_max_ps(overlap, _mm_setzero_ps()));
      };
      _mm_storeu_ps(column, _mm_add_ps(_mm_loadu_ps(column), add(0.f)));
      double* tail = reinterpret_cast<double*>(column + 4);  // layers 4, 5 as the low half
      const __m128 sum = _mm_add_ps(_mm_castpd_ps(_mm_load_sd(tail)), add(4.f));
      _mm_store_sd(tail, _mm_castps_pd(sum));
      return;
    }
#endif
    // Branch-free over the few paper layers: the compiler vectorises it and
    // no mispredicted loop bounds stall the scan.
    const int depth = Depth > 0 ? Depth : layers_;
    for (int k = 0; k < depth; ++k) {
      const float overlap = std::min(hi, float(k + 1)) - std::max(lo, float(k));
      column[k] += density * std::max(overlap, 0.f);
    }
  }

  /// The y where lo <= a * y + px * b_per_px <= hi, for each column line px:
  /// [lo_at0 + px * slope, hi_at0 + px * slope], so the divisions are made
  /// once per rod segment rather than once per column line.
  struct LinearClip {
    bool flat;  // a == 0: the constraint holds for every y or for none
    float lo_at0, hi_at0, slope;
  };
  static LinearClip make_clip(float a, float b_per_px, float lo, float hi) {
    if (std::fabs(a) < 1e-7f) return {true, lo, hi, b_per_px};
    const float inv = 1.f / a;
    float ya = lo * inv, yb = hi * inv;
    if (ya > yb) std::swap(ya, yb);
    return {false, ya, yb, -b_per_px * inv};
  }
  /// Intersects [y0, y1] with the clip's range at px; empties it (y1 < y0) if none.
  static void apply(const LinearClip& c, float px, float& y0, float& y1) {
    if (c.flat) {
      const float b = px * c.slope;
      if (b < c.lo_at0 || b > c.hi_at0) y1 = y0 - 1.f;
      return;
    }
    y0 = std::max(y0, c.lo_at0 + px * c.slope);
    y1 = std::min(y1, c.hi_at0 + px * c.slope);
  }

  template <int Depth>
  void draw_rod(const Rod& rod, const Placement& pl, int i0, int i1) {
    const int depth = Depth > 0 ? Depth : layers_;
    const float cx = rod.cx + pl.shift_x, cy = rod.cy + pl.shift_y;
    const float* knots = knots_.data() + std::size_t(rod.first_knot) * 3;
    const int segments = static_cast<int>(rod.knot_count) - 1;
    const float step = segments > 1 ? kKnotStep : 2 * rod.half_length;
    const float inv_step = 1.f / std::max(step, 1e-3f);
    float* pulp = canvas_->pulp_data();
    // A rod crosses many stripes and meets each in a few of its segments:
    // those whose t can put a column within the rod's reach of [i0, i1).
    // (Only a pruning: each segment is clipped to the stripe below.)
    int m_first = 0, m_last = segments - 1;
    if (std::fabs(rod.ux) > 0.05f) {
      const float margin = rod.reach * std::fabs(rod.uy) + 1.f;
      float ta = (i0 - margin - cx) / rod.ux, tb = (i1 + margin - cx) / rod.ux;
      if (ta > tb) std::swap(ta, tb);
      m_first = std::max(m_first, static_cast<int>(std::floor((ta + rod.half_length) * inv_step)));
      m_last = std::min(m_last, static_cast<int>(std::floor((tb + rod.half_length) * inv_step)));
    }
    // One knot segment at a time, each clipped to its own reach around its
    // own wander, so the loops visit little more than the rod itself.
    for (int m = m_first; m <= m_last; ++m) {
      const float* a = knots + 3 * m;
      const float t0 = m * step, t1 = std::min(2 * rod.half_length, (m + 1) * step);
      if (t1 <= t0) continue;
      const float r_max = std::max(a[0], a[3]);
      const float d_lo = std::min(a[1], a[4]) - r_max, d_hi = std::max(a[1], a[4]) + r_max;
      // Along t = px*ux + py*uy + half_length, sideways d = -px*uy + py*ux,
      // with (px, py) the column centre relative to the rod centre.
      const float ta = t0 - rod.half_length, tb = t1 - rod.half_length;
      float xs[4] = {ta * rod.ux - d_lo * rod.uy, ta * rod.ux - d_hi * rod.uy, tb * rod.ux - d_lo * rod.uy,
                     tb * rod.ux - d_hi * rod.uy};
      const float x_lo = std::min(std::min(xs[0], xs[1]), std::min(xs[2], xs[3])) + cx;
      const float x_hi = std::max(std::max(xs[0], xs[1]), std::max(xs[2], xs[3])) + cx;
      const int ia = std::max(i0, static_cast<int>(std::floor(x_lo - 0.5f)));
      const int ib = std::min(i1, static_cast<int>(std::ceil(x_hi + 0.5f)));
      if (ia >= ib) continue;
      const LinearClip side = make_clip(rod.ux, -rod.uy, d_lo, d_hi);
      const LinearClip along = make_clip(rod.uy, rod.ux, ta, tb);
      // Linear in t along the segment: radius, wander and cut as r0 + t * dr.
      const float dr = (a[3] - a[0]) * inv_step, dw = (a[4] - a[1]) * inv_step, dc = (a[5] - a[2]) * inv_step;
      const float r0 = a[0] - t0 * dr, w0 = a[1] - t0 * dw, c0 = a[2] - t0 * dc;
      const bool cut_segment = std::min(a[2], a[5]) < 0.5f * kNoCut;
      for (int i = ia; i < ib; ++i) {
        const float px = i + 0.5f - cx;
        float y0 = -1e30f, y1 = 1e30f;
        apply(side, px, y0, y1);
        apply(along, px, y0, y1);
        if (y1 < y0) continue;
        const int ja = std::max(0, static_cast<int>(std::ceil(y0 + cy - 0.5f)));
        const int jb = std::min(p_.size_y - 1, static_cast<int>(std::floor(y1 + cy - 0.5f)));
        float* column = pulp + canvas_->paper_index(i, std::max(ja, 0), 0);
        // t and the sideways offset are linear in j as well.
        const float py_a = ja + 0.5f - cy;
        const float t_a = px * rod.ux + py_a * rod.uy + rod.half_length;
        const float s_a = -px * rod.uy + py_a * rod.ux;
        for (int j = ja; j <= jb; ++j, column += depth) {
          const float dj = float(j - ja);
          const float t = t_a + dj * rod.uy;
          if (t < t0 || t >= t1) continue;  // each column belongs to one segment
          const float radius = r0 + t * dr;
          const float e = s_a + dj * rod.ux - (w0 + t * dw);
          if (std::fabs(e) >= radius) continue;
          const float half = std::sqrt(radius * radius - e * e);
          const float zc = rod.cz + rod.slope * (t - rod.half_length);
          float lo = zc - half, hi = zc + half;
          if (cut_segment) {
            const float cut = c0 + t * dc;
            if (cut < 0.5f * kNoCut) {
              // Keep the part of the cross-section with e*cos + dz*sin <= cut*radius.
              const float limit = cut * radius - e * rod.cut_cos;
              if (rod.cut_sin > 0.05f) hi = std::min(hi, zc + limit / rod.cut_sin);
              else if (rod.cut_sin < -0.05f) lo = std::max(lo, zc + limit / rod.cut_sin);
              else if (limit < 0.f) continue;
            }
          }
          if (hi > lo) add_interval<Depth>(column, lo, hi, rod.density);
        }
      }
    }
  }

  template <int Depth>
  void draw_disk(const Disk& disk, const Placement& pl, int i0, int i1) {
    const float cx = disk.cx + pl.shift_x, cy = disk.cy + pl.shift_y;
    const float reach = disk.radius + 0.5f;
    const int ia = std::max(i0, static_cast<int>(std::floor(cx - reach)));
    const int ib = std::min(i1, static_cast<int>(std::ceil(cx + reach)) + 1);
    const float lo = disk.cz - 0.5f * disk.thickness, hi = disk.cz + 0.5f * disk.thickness;
    float* talc = canvas_->talc_data();
    for (int i = ia; i < ib; ++i) {
      const float px = i + 0.5f - cx;
      if (std::fabs(px) >= reach) continue;
      const float half = std::sqrt(reach * reach - px * px);
      const int ja = std::max(0, static_cast<int>(std::ceil(cy - half - 0.5f)));
      const int jb = std::min(p_.size_y - 1, static_cast<int>(std::floor(cy + half - 0.5f)));
      for (int j = ja; j <= jb; ++j) {
        const float py = j + 0.5f - cy;
        // Anti-aliased rim: the share of the column inside the disk edge.
        const float coverage = std::clamp(disk.radius - std::sqrt(px * px + py * py) + 0.5f, 0.f, 1.f);
        if (coverage <= 0.f) continue;
        add_interval<Depth>(talc + canvas_->paper_index(i, j, 0), lo, hi, disk.density * coverage);
      }
    }
  }

  /// Densities on a grid of 1/4096: far finer than any optical effect, and
  /// the zero low bits let the compressed .vdb shrink by half (exact either
  /// way). 1 - p stays on the grid, so (L - P) U P stays exact too.
  /// Rounds half up (v >= 0: densities are), branch-free and without the
  /// library call std::round costs on baseline x86-64.
  static float quantize(float v) {
    return static_cast<float>(static_cast<std::int32_t>(v * 4096.f + 0.5f)) * (1.f / 4096.f);
  }

  /// Clamps the sums and applies (L - P) U P: talc only where pulp left room.
  void combine() {
    float* pulp = canvas_->pulp_data();
    float* talc = canvas_->talc_data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, canvas_->paper_voxel_count(), 1 << 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t n = r.begin(); n < r.end(); ++n) {
                          const float p = quantize(std::min(pulp[n], 1.f));
                          pulp[n] = p;
                          talc[n] = quantize(std::min(talc[n], 1.f - p));
                        }
                      });
  }

  /// Sum in fixed chunks, added in order: the same figure whatever the threads.
  static double ordered_sum(const float* v, std::size_t n) {
    constexpr std::size_t kChunk = 1 << 16;
    std::vector<double> partial((n + kChunk - 1) / kChunk, 0.0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, partial.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t c = r.begin(); c < r.end(); ++c) {
        double s = 0;
        for (std::size_t k = c * kChunk, end = std::min(n, k + kChunk); k < end; ++k) s += v[k];
        partial[c] = s;
      }
    });
    double total = 0;
    for (double s : partial) total += s;
    return total;
  }

  Canvas* canvas_;  // null when only making primitives for a measure
  const PaperParams& p_;
  std::uint64_t seed_;
  bool unit_density_;
  int layers_;  // of the canvas drawn into: the sheet's, or a deeper scratch volume's
  std::vector<Rod> rods_;
  std::vector<float> knots_;
  std::vector<Disk> disks_;
  std::vector<std::vector<Placement>> rod_bins_, disk_bins_;
};

}  // namespace

CanvasShape paper_shape(const PaperParams& p) {
  CanvasShape s;
  s.size_x = p.size_x;
  s.size_y = p.size_y;
  s.paper_depth = p.depth;
  s.size_z = p.depth + p.headroom;
  s.voxel_size_mm = static_cast<float>(p.voxel_size_mm);
  s.solid_threshold = static_cast<float>(p.solid_threshold);
  return s;
}

PaperStats generate_paper(Canvas& canvas, const PaperParams& params, std::uint64_t seed, ProgressSink& progress) {
  if (canvas.size_x() != params.size_x || canvas.size_y() != params.size_y || canvas.paper_depth() != params.depth)
    throw std::logic_error("generate_paper: canvas shape does not match the paper parameters");
  return PaperBuilder(&canvas, params, seed).run(progress);
}

GeneratedVolumes measure_primitive_volumes(const PaperParams& params, std::uint64_t seed) {
  PaperBuilder builder(nullptr, params, seed);  // only the primitives: no voxels needed
  builder.make_primitives();
  return builder.integrate_volumes();
}

GeneratedVolumes draw_primitive_volumes(const PaperParams& params, std::uint64_t seed, ProgressSink& progress) {
  PaperBuilder probe(nullptr, params, seed);
  probe.make_primitives();
  const auto [lo, hi] = probe.z_extent();
  CanvasShape shape = paper_shape(params);
  shape.paper_depth = static_cast<int>(std::ceil(hi) - std::floor(lo));
  shape.size_z = shape.paper_depth;
  Canvas scratch(shape);
  PaperBuilder builder(&scratch, params, seed, true);
  builder.make_primitives();
  builder.lift(-std::floor(lo));
  progress.begin("paper primitives");
  const GeneratedVolumes v = builder.draw_volumes(progress);
  progress.end();
  return v;
}

PrimitiveShares primitive_shares(const PaperParams& p) {
  PrimitiveShares s;
  s.pulp_volume = double(p.pulp.count) * kPi * p.pulp.radius * p.pulp.radius * p.pulp.length;
  s.talc_volume = double(p.talc.count) * kPi * p.talc.radius * p.talc.radius * p.talc.thickness;
  return s;
}

}  // namespace pencilvox
