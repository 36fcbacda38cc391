// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/paper.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <tuple>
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
constexpr int kBandStripes = 8;     // stripes drawn with one set of fibers (PaperBuilder::draw)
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

/// Half the extent of a rod's bounding box along an axis whose direction
/// cosine with the rod's axis is `u`.
float half_extent(float u, const Rod& rod) { return std::fabs(u) * rod.half_length + rod.reach; }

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
  /// Draws into `layers` layers: the sheet's, or a deeper scratch volume's.
  /// With unit_density, every primitive is drawn with density 1 and the sums
  /// are left unclamped, so each voxel holds the volume of the primitives
  /// that cover it (draw_primitive_volumes).
  PaperBuilder(const PaperParams& p, std::uint64_t seed, int layers, bool unit_density = false)
      : p_(p), seed_(seed), unit_density_(unit_density), layers_(layers) {}

  /// Makes every primitive without drawing it: for measures.
  void make_primitives() {
    const Survey survey = survey_fibers();
    std::vector<std::uint32_t> all(static_cast<std::size_t>(p_.pulp.count));
    for (std::size_t f = 0; f < all.size(); ++f) all[f] = static_cast<std::uint32_t>(f);
    make_fibers(all, survey);
    make_disks();
  }

  /// The z-range [lo, hi) that holds every primitive made whole.
  std::pair<float, float> z_extent() const {
    float lo = 0.f, hi = float(p_.depth);
    for (const Rod& rod : rods_) {
      const float e = std::fabs(rod.slope) * rod.half_length + rod.reach;
      lo = std::min(lo, rod.cz - e), hi = std::max(hi, rod.cz + e);
    }
    for (const Disk& d : disks_) lo = std::min(lo, d.cz - 0.5f * d.thickness), hi = std::max(hi, d.cz + 0.5f * d.thickness);
    return {lo, hi};
  }

  /// Raises every primitive made from now on by dz, so a scratch volume
  /// deeper than the sheet holds them whole.
  void lift(float dz) { lift_ = dz; }

  /// Draws the primitives (lifted) with unit density and sums the two
  /// densities over the volume.
  GeneratedVolumes draw_volumes(ProgressSink& progress) {
    draw(progress);
    GeneratedVolumes v;
    for (double x : stripe_pulp_) v.pulp += x;  // in stripe order: the same sum whatever the threads
    for (double x : stripe_talc_) v.talc += x;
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

  PaperStats run(Canvas& canvas, ProgressSink& progress) {
    progress.begin("paper");
    canvas_ = &canvas;
    draw(progress);
    canvas.rebuild_height();
    progress.end();
    PaperStats s;
    s.fibers = p_.pulp.count;
    s.fibrils = fibrils_;
    s.disks = static_cast<std::int64_t>(disks_.size());
    return s;
  }

 private:
  // ---- drawing, band by band ------------------------------------------------
  /// The sheet is drawn in bands of kBandStripes stripes, each with only the
  /// fibers that reach it, made again from their own random streams: a
  /// sheet's fibers at once would cost more memory than its packed paper
  /// (a blank A4 sheet has half a million). The fibers of a band keep their
  /// order (fibers by index, then their fibrils), so each stripe adds up the
  /// same primitives in the same order as if all were made at once.
  void draw(ProgressSink& progress) {
    const int stripes = (p_.size_x + kStripe - 1) / kStripe;
    make_disks();
    bin_disks(stripes);
    const Survey survey = survey_fibers();
    stripe_pulp_.assign(canvas_ ? 0 : static_cast<std::size_t>(stripes), 0.0);
    stripe_talc_.assign(stripe_pulp_.size(), 0.0);
    std::atomic<int> done{0};
    for (int b0 = 0; b0 < stripes; b0 += kBandStripes) {
      const int b1 = std::min(stripes, b0 + kBandStripes);
      make_fibers(fibers_reaching(survey, b0, b1), survey);
      bin_rods(b0, b1);
      // Every preset has 6 layers: with the depth known at compile time the
      // layer loop of each column visit unrolls into a few vector operations.
      if (layers_ == 6) rasterize_band<6>(b0, b1, stripes, done, progress);
      else rasterize_band<0>(b0, b1, stripes, done, progress);
      rods_ = {}, knots_ = {}, rod_bins_ = {};
    }
  }

  /// What each fiber makes, found by making it once and keeping only this:
  /// its x-range, its fibrils included (unwrapped: it may pass the sheet's
  /// edges), and how many rods and knot floats it has.
  struct Survey {
    std::vector<std::pair<float, float>> reach;
    std::vector<std::uint32_t> rods, knots;
  };
  Survey survey_fibers() {
    const std::size_t n = static_cast<std::size_t>(p_.pulp.count);
    Survey survey{std::vector<std::pair<float, float>>(n), std::vector<std::uint32_t>(n), std::vector<std::uint32_t>(n)};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
      std::vector<Rod> rods;
      std::vector<float> knots;
      for (std::size_t f = r.begin(); f < r.end(); ++f) {
        rods.clear(), knots.clear();
        make_fiber(f, rods, knots);
        float lo = 1e30f, hi = -1e30f;
        for (const Rod& rod : rods) {
          const float ex = half_extent(rod.ux, rod);
          lo = std::min(lo, rod.cx - ex), hi = std::max(hi, rod.cx + ex);
        }
        survey.reach[f] = {lo, hi};
        survey.rods[f] = static_cast<std::uint32_t>(rods.size());
        survey.knots[f] = static_cast<std::uint32_t>(knots.size());
      }
    });
    fibrils_ = 0;
    for (std::uint32_t c : survey.rods) fibrils_ += std::int64_t(c) - 1;
    return survey;
  }

  /// The fibers whose x-range meets stripes [b0, b1) at some wrap-around
  /// shift, in index order.
  std::vector<std::uint32_t> fibers_reaching(const Survey& survey, int b0, int b1) const {
    const float x0 = float(b0 * kStripe), x1 = float(b1 * kStripe);
    std::vector<std::uint32_t> ids;
    for (std::size_t f = 0; f < survey.reach.size(); ++f) {
      const float lo = survey.reach[f].first, hi = survey.reach[f].second;  // (C++17 lambdas cannot capture bindings)
      bool meets = false;
      for_each_wrap(lo, hi, p_.size_x, [&](float sx) { meets = meets || (lo + sx < x1 && hi + sx >= x0); });
      if (meets) ids.push_back(static_cast<std::uint32_t>(f));
    }
    return ids;
  }

  // ---- primitives -----------------------------------------------------------
  /// Makes the fibers `ids` (in index order) and their fibrils into rods_:
  /// the fibers first, then all fibrils, each fiber's in its slots (known
  /// from the survey), so they are made in parallel straight into place.
  void make_fibers(const std::vector<std::uint32_t>& ids, const Survey& survey) {
    const std::size_t n = ids.size();
    std::vector<std::size_t> fibril_at(n + 1, 0), knot_at(n + 1, 0);
    for (std::size_t c = 0; c < n; ++c) {
      fibril_at[c + 1] = fibril_at[c] + survey.rods[ids[c]] - 1;
      knot_at[c + 1] = knot_at[c] + survey.knots[ids[c]];
    }
    rods_.assign(n + fibril_at[n], Rod{});
    knots_.assign(knot_at[n], 0.f);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
      std::vector<Rod> rods;
      std::vector<float> knots;
      for (std::size_t c = r.begin(); c < r.end(); ++c) {
        rods.clear(), knots.clear();
        make_fiber(ids[c], rods, knots);
        std::copy(knots.begin(), knots.end(), knots_.begin() + std::ptrdiff_t(knot_at[c]));
        std::size_t first = knot_at[c] / 3;
        for (std::size_t m = 0; m < rods.size(); ++m) {
          Rod& rod = rods_[m == 0 ? c : n + fibril_at[c] + m - 1];
          rod = rods[m];
          rod.first_knot = static_cast<std::uint32_t>(first);
          first += rods[m].knot_count;
        }
      }
    });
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
    for (Rod& r : rods) r.cz += lift_;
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
        disk.cz += lift_;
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
  /// f(stripe, shift_x, shift_y) for each stripe in [s_begin, s_end) that the
  /// box [x0, x1] x [y0, y1] meets at each wrap-around shift.
  template <class F>
  void for_each_stripe(float x0, float x1, float y0, float y1, int s_begin, int s_end, F&& f) const {
    for_each_wrap(x0, x1, p_.size_x, [&](float sx) {
      for_each_wrap(y0, y1, p_.size_y, [&](float sy) {
        const int s0 = std::max(s_begin, static_cast<int>(std::floor((x0 + sx) / kStripe)));
        const int s1 = std::min(s_end - 1, static_cast<int>(std::floor((x1 + sx) / kStripe)));
        for (int s = s0; s <= s1; ++s) f(s, sx, sy);
      });
    });
  }

  void bin_disks(int stripes) {
    disk_bins_.assign(static_cast<std::size_t>(stripes), {});
    for (std::uint32_t d = 0; d < disks_.size(); ++d) {
      const Disk& disk = disks_[d];
      const float e = disk.radius + 1.f;
      for_each_stripe(disk.cx - e, disk.cx + e, disk.cy - e, disk.cy + e, 0, stripes, [&](int s, float sx, float sy) {
        disk_bins_[static_cast<std::size_t>(s)].push_back({d, sx, sy});
      });
    }
  }

  /// The rods made, into the stripes [b0, b1) (rod_bins_[s - b0]).
  void bin_rods(int b0, int b1) {
    rod_bins_.assign(static_cast<std::size_t>(b1 - b0), {});
    for (std::uint32_t r = 0; r < rods_.size(); ++r) {
      const Rod& rod = rods_[r];
      const float ex = half_extent(rod.ux, rod), ey = half_extent(rod.uy, rod);
      for_each_stripe(rod.cx - ex, rod.cx + ex, rod.cy - ey, rod.cy + ey, b0, b1, [&](int s, float sx, float sy) {
        rod_bins_[static_cast<std::size_t>(s - b0)].push_back({r, sx, sy});
      });
    }
  }

  // ---- scan conversion ------------------------------------------------------
  /// A stripe's densities while it is drawn: floats, unclamped, its columns
  /// x-major and z fastest from column (i0, 0); pulp, then talc.
  struct Scratch {
    std::vector<float> pulp, talc;
  };
  std::size_t column_at(int li, int j) const { return (static_cast<std::size_t>(li) * p_.size_y + j) * layers_; }

  /// Depth: the layers if fixed at compile time, 0 for layers_.
  template <int Depth>
  void rasterize_band(int b0, int b1, int stripes, std::atomic<int>& done, ProgressSink& progress) {
    std::atomic<bool> cancelled{false};
    tbb::parallel_for(tbb::blocked_range<int>(b0, b1, 1), [&](const tbb::blocked_range<int>& range) {
      Scratch& scratch = scratch_.local();
      for (int s = range.begin(); s < range.end(); ++s) {
        if (cancelled.load()) return;
        const int i0 = s * kStripe, i1 = std::min(p_.size_x, i0 + kStripe);
        const std::size_t voxels = column_at(i1 - i0, 0);
        scratch.pulp.assign(voxels, 0.f);
        scratch.talc.assign(voxels, 0.f);
        for (const Placement& pl : rod_bins_[static_cast<std::size_t>(s - b0)])
          draw_rod<Depth>(rods_[pl.index], pl, i0, i1, scratch.pulp.data());
        for (const Placement& pl : disk_bins_[static_cast<std::size_t>(s)])
          draw_disk<Depth>(disks_[pl.index], pl, i0, i1, scratch.talc.data());
        finish_stripe(s, i0, i1, scratch);
        const int n = ++done;
        if (!progress.update(0.9 * n / stripes)) cancelled.store(true);
      }
    });
    if (cancelled.load()) throw Cancelled();
  }

  /// Densities on a grid of 1/4096 (kPaperSteps): far finer than any optical
  /// effect, exact in the packed paper (core/packed_paper.h), and 1 - p stays
  /// on the grid, so (L - P) U P stays exact too. Rounds half up (v >= 0:
  /// densities are), branch-free and without the library call std::round
  /// costs on baseline x86-64.
  static int steps(float v) { return static_cast<std::int32_t>(v * float(kPaperSteps) + 0.5f); }

  /// A drawn stripe into the canvas: the sums clamped and (L - P) U P (talc
  /// only where pulp left room), packed. Or, drawing volumes, its sums.
  void finish_stripe(int s, int i0, int i1, const Scratch& scratch) {
    if (!canvas_) {
      double pulp = 0, talc = 0;
      for (float v : scratch.pulp) pulp += v;
      for (float v : scratch.talc) talc += v;
      stripe_pulp_[static_cast<std::size_t>(s)] = pulp, stripe_talc_[static_cast<std::size_t>(s)] = talc;
      return;
    }
    const std::size_t voxels = column_at(i1 - i0, 0);
    const std::size_t first = canvas_->paper_index(i0, 0, 0);
    for (std::size_t n = 0; n < voxels; ++n) {
      const int p = steps(std::min(scratch.pulp[n], 1.f));
      const int t = steps(std::min(scratch.talc[n], 1.f - float(p) * kPaperStep));
      canvas_->set_paper_steps(first + n, p, t);
    }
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
  void draw_rod(const Rod& rod, const Placement& pl, int i0, int i1, float* pulp) {
    const int depth = Depth > 0 ? Depth : layers_;
    const float cx = rod.cx + pl.shift_x, cy = rod.cy + pl.shift_y;
    const float* knots = knots_.data() + std::size_t(rod.first_knot) * 3;
    const int segments = static_cast<int>(rod.knot_count) - 1;
    const float step = segments > 1 ? kKnotStep : 2 * rod.half_length;
    const float inv_step = 1.f / std::max(step, 1e-3f);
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
        float* column = pulp + column_at(i - i0, std::max(ja, 0));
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
  void draw_disk(const Disk& disk, const Placement& pl, int i0, int i1, float* talc) {
    const float cx = disk.cx + pl.shift_x, cy = disk.cy + pl.shift_y;
    const float reach = disk.radius + 0.5f;
    const int ia = std::max(i0, static_cast<int>(std::floor(cx - reach)));
    const int ib = std::min(i1, static_cast<int>(std::ceil(cx + reach)) + 1);
    const float lo = disk.cz - 0.5f * disk.thickness, hi = disk.cz + 0.5f * disk.thickness;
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
        add_interval<Depth>(talc + column_at(i - i0, j), lo, hi, disk.density * coverage);
      }
    }
  }

  Canvas* canvas_ = nullptr;  // drawn into; null when drawing volumes or only making primitives
  const PaperParams& p_;
  std::uint64_t seed_;
  bool unit_density_;
  int layers_;        // drawn into: the sheet's, or a deeper scratch volume's
  float lift_ = 0.f;  // added to every primitive's z (lift)
  std::int64_t fibrils_ = 0;
  std::vector<double> stripe_pulp_, stripe_talc_;  // drawing volumes: each stripe's sums
  tbb::enumerable_thread_specific<Scratch> scratch_;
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
  return PaperBuilder(params, seed, canvas.paper_depth()).run(canvas, progress);
}

GeneratedVolumes measure_primitive_volumes(const PaperParams& params, std::uint64_t seed) {
  PaperBuilder builder(params, seed, params.depth);  // only the primitives: no voxels needed
  builder.make_primitives();
  return builder.integrate_volumes();
}

GeneratedVolumes draw_primitive_volumes(const PaperParams& params, std::uint64_t seed, ProgressSink& progress) {
  float lo = 0.f, hi = 0.f;
  {
    PaperBuilder probe(params, seed, params.depth);
    probe.make_primitives();
    std::tie(lo, hi) = probe.z_extent();
  }
  // A volume deep enough to hold every primitive whole, drawn stripe by
  // stripe and summed: no canvas (whose paper holds only densities in [0, 1]).
  PaperBuilder builder(params, seed, static_cast<int>(std::ceil(hi) - std::floor(lo)), true);
  builder.lift(-std::floor(lo));
  progress.begin("paper primitives");
  const GeneratedVolumes v = builder.draw_volumes(progress);
  progress.end();
  return v;
}

std::size_t paper_generator_bytes(const PaperParams& p, int threads) {
  const double fibers = double(std::max<std::int64_t>(0, p.pulp.count));
  const double disks = double(std::max<std::int64_t>(0, p.talc.count));
  const double length = std::max(0.0, p.pulp.length);
  const double fibrils = p.pulp.fringe * length;  // per fiber, on average
  // A fiber as make_fibers and bin_rods keep it: its rod and knots, its
  // fibrils (two knots each), a placement per stripe it crosses.
  const double knots = 3.0 * sizeof(float) * (std::ceil(1.3 * length / kKnotStep) + 1);
  const double per_fiber = sizeof(Rod) + knots + fibrils * (sizeof(Rod) + 6 * sizeof(float)) +
                           sizeof(Placement) * (std::min(length / kStripe, double(kBandStripes)) + 1 +
                                                2 * fibrils);
  // The fibers of a band: those whose x-range (up to 1.3 lengths plus the
  // fibrils' reach) meets its columns.
  const double band = kBandStripes * kStripe, reach = 1.3 * length + 6 * p.pulp.radius + 12;
  const double band_share = p.size_x > 0 ? std::min(1.0, (band + reach) / p.size_x) : 1.0;
  const double survey = fibers * (2 * sizeof(float) + 2 * sizeof(std::uint32_t));
  const double disk_bytes = disks * (sizeof(Disk) + 2 * sizeof(Placement));
  const double scratch = 2.0 * sizeof(float) * kStripe * std::max(p.size_y, 0) * std::max(p.depth, 0) * std::max(threads, 1);
  return static_cast<std::size_t>(survey + fibers * band_share * per_fiber + disk_bytes + scratch);
}

PrimitiveShares primitive_shares(const PaperParams& p) {
  PrimitiveShares s;
  s.pulp_volume = double(p.pulp.count) * kPi * p.pulp.radius * p.pulp.radius * p.pulp.length;
  s.talc_volume = double(p.talc.count) * kPi * p.talc.radius * p.talc.radius * p.talc.thickness;
  return s;
}

}  // namespace pencilvox
