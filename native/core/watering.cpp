// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/watering.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/accessibility.h"
#include "core/fixing.h"
#include "core/stroke_lanes.h"

namespace pencilvox {

namespace {

// The model's constants. A voxel dissolves when its degree passes
// kThreshold; at the defaults (water, pressure 0.5) a fully soluble voxel
// with a medium binder has a degree of 0.75 x noise in [0.5, 1.5).
constexpr float kThreshold = 0.35f;
// Below a source, a voxel begins to dissolve with probability
// 1 - kBelowHold x binder (paper 3.5.1: "depending on the bonding agent"),
// and then takes the same degree test as a wetted voxel.
constexpr float kBelowHold = 0.5f;
// The thinnest probe a brush pressed hard can become, voxels.
constexpr float kMinProbe = 0.5f;

/// The polyline by arc length: where the point at arc length t and sideways
/// offset s lies. Past the end, the last segment goes on straight.
class Streamline {
 public:
  explicit Streamline(const std::vector<StrokePoint>& points) {
    for (std::size_t n = 0; n + 1 < points.size(); ++n) {
      const float dx = points[n + 1].x - points[n].x, dy = points[n + 1].y - points[n].y;
      const float len = std::sqrt(dx * dx + dy * dy);
      if (!(len > 0.f)) continue;
      segments_.push_back({points[n].x, points[n].y, dx / len, dy / len, length_, len, points[n].pressure,
                           points[n + 1].pressure});
      length_ += len;
    }
  }
  float length() const { return length_; }
  struct Segment {
    float ax, ay, vx, vy, start, length, pa, pb;
  };
  const std::vector<Segment>& segments() const { return segments_; }
  /// Segment holding arc length t, from a hint that only grows.
  std::size_t find(float t, std::size_t hint) const {
    while (hint + 1 < segments_.size() && t >= segments_[hint + 1].start) ++hint;
    return hint;
  }
  /// How far the point at offset s moves from arc length t0, on segment
  /// `from`, to arc length t0 + d: d v while it stays on that segment (the
  /// same shift, to the bit, for every column that starts there), else the
  /// difference of the two points, in double.
  void shift(float t0, float s, std::size_t from, double d, std::size_t& hint, double& dx, double& dy) const {
    hint = find(static_cast<float>(t0 + d), hint);
    const Segment& a = segments_[from];
    if (hint == from) {
      dx = double(a.vx) * d, dy = double(a.vy) * d;
      return;
    }
    const Segment& b = segments_[hint];
    const double ua = double(t0) - a.start, ub = double(t0) + d - b.start;
    dx = (b.ax + b.vx * ub - double(b.vy) * s) - (a.ax + a.vx * ua - double(a.vy) * s);
    dy = (b.ay + b.vy * ub + double(b.vx) * s) - (a.ay + a.vy * ua + double(a.vx) * s);
  }

 private:
  std::vector<Segment> segments_;
  float length_ = 0.f;
};

/// One source voxel: emptied, its whole pigment in the water.
struct SourceVoxel {
  int k;
  PigmentVoxel pigment;
};

/// A footprint column that holds source voxels, with its place on the
/// stroke: arc length t of its centre, sideways offset s, and its segment.
struct SourceColumn {
  int x, y;
  float t, s;
  std::size_t segment;
  std::size_t first, count;  ///< its voxels in the list of source voxels
};

/// A pigment packet in double, for sums over many sources that must not drift.
struct Packet {
  static constexpr int kChannels = 9;
  double v[kChannels] = {};
  void add(const PigmentVoxel& p, double f) {
    const float in[kChannels] = {p.amount, p.k.r, p.k.g, p.k.b, p.s.r, p.s.g, p.s.b, p.soluble, p.binder};
    for (int c = 0; c < kChannels; ++c) v[c] += f * in[c];
  }
  PigmentVoxel voxel() const {
    auto f = [&](int c) { return static_cast<float>(std::max(0.0, v[c])); };
    return {f(0), {f(1), f(2), f(3)}, {f(4), f(5), f(6)}, f(7), f(8)};
  }
};

/// Sink columns of one stroke, accumulated before anything settles, so the
/// order of sources does not matter and every sink settles once.
class Sinks {
 public:
  explicit Sinks(Rect box) : box_(box), slot_(std::size_t(std::max(0, box.width())) * std::max(0, box.height()), -1) {}
  void add(int i, int j, const PigmentVoxel& p, double f) {
    Packet* at = nullptr;
    if (box_.contains(i, j)) {
      int& slot = slot_[std::size_t(j - box_.y0) * box_.width() + (i - box_.x0)];
      if (slot < 0) {
        slot = static_cast<int>(packets_.size());
        packets_.push_back({});
      }
      at = &packets_[static_cast<std::size_t>(slot)];
    } else {
      at = &outside_[{j, i}];  // only where a corner's offset leaves the footprints: rare
    }
    at->add(p, f);
  }
  /// f(i, j, packet) for every sink, row by row over the box, then the rest.
  template <class F>
  void settle(F&& f) const {
    for (int j = box_.y0; j < box_.y1; ++j)
      for (int i = box_.x0; i < box_.x1; ++i) {
        const int slot = slot_[std::size_t(j - box_.y0) * box_.width() + (i - box_.x0)];
        if (slot >= 0) f(i, j, packets_[static_cast<std::size_t>(slot)]);
      }
    for (const auto& [ji, p] : outside_) f(ji.second, ji.first, p);
  }

 private:
  Rect box_;
  std::vector<int> slot_;
  std::vector<Packet> packets_;
  std::map<std::pair<int, int>, Packet> outside_;
};

Rect grown(Rect r, int by, int nx, int ny) {
  return {std::max(0, r.x0 - by), std::max(0, r.y0 - by), std::min(nx, r.x1 + by), std::min(ny, r.y1 + by)};
}

Rect bounds_union(Rect a, Rect b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

}  // namespace

float water_probe_radius(const WaterStroke& w, float pressure) {
  if (w.probe_radius > 0.f) return w.probe_radius;
  // Pressed harder, the hairs splay into the grain: the probe narrows.
  return std::max(kMinProbe, 0.5f * w.thickness * (1.5f - pressure));
}

int water_kernel_length(const WaterStroke& w) {
  // More water carries pigment further, and so does a quicker stroke.
  return static_cast<int>(std::lround(w.kernel_length * (0.5f + w.water) * (0.5f + w.speed)));
}

float water_retained(const WaterStroke& w) {
  // A damp brush soaks up more of what it dissolves than a loaded one.
  return 0.75f + 0.2f * w.water;
}

WaterReport apply_water(Canvas& canvas, const WaterStroke& stroke, float tolerance, Rng& rng) {
  WaterReport report;
  const Streamline line(stroke.points);
  const int L = water_kernel_length(stroke);
  report.kernel_length = L;
  const int nx = canvas.size_x(), ny = canvas.size_y();

  // ---- 1. dissolution, segment by segment on the current height field -----
  std::vector<SegmentFootprint> footprints;
  Rect box;
  for (const auto& seg : line.segments()) {
    footprints.push_back(segment_footprint(seg.ax, seg.ay, seg.ax + seg.vx * seg.length, seg.ay + seg.vy * seg.length,
                                           stroke.width, nx, ny));
    box = bounds_union(box, footprints.back().bounds);
  }
  box = grown(box, 2, nx, ny);
  // A column in two segments' footprints (at a corner) is the first one's.
  std::vector<std::uint8_t> seen(std::size_t(std::max(0, box.width())) * std::max(0, box.height()), 0);
  std::vector<SourceColumn> columns;
  std::vector<SourceVoxel> voxels;
  const float water_factor = 0.5f + stroke.water;
  for (std::size_t n = 0; n < footprints.size(); ++n) {
    const SegmentFootprint& fp = footprints[n];
    const auto& seg = line.segments()[n];
    report.clipped_columns += fp.clipped;
    if (fp.columns == 0) continue;
    // One probe per segment, at the segment's mean pressure: ODA is a
    // closing over the whole footprint, not a per-column quantity.
    const float radius = water_probe_radius(stroke, 0.5f * (seg.pa + seg.pb));
    const OdaField oda = compute_oda({canvas.height_data(), nx, ny}, fp.bounds, radius);
    for (const auto& lane : fp.lanes)
      for (const LaneColumn& col : lane) {
        std::uint8_t& mark = seen[std::size_t(col.y - box.y0) * box.width() + (col.x - box.x0)];
        if (mark) continue;
        mark = 1;
        ++report.footprint_columns;
        if (oda.at(col.x, col.y) >= tolerance) continue;
        ++report.accessible_columns;
        const Canvas::PigmentColumn column = canvas.pigment_column(col.x, col.y);
        if (!column.amount) continue;
        const float pressure = seg.pa + (seg.pb - seg.pa) * (col.t / seg.length);
        const float press_factor = 0.5f + pressure;
        // The brush wets the top solid voxel and any loose pigment above it.
        const int h = canvas.height(col.x, col.y);
        const std::size_t first = voxels.size();
        bool source_above = false;
        // Above the tile's window there is no pigment: nothing to wet there.
        for (int k = column.z_end - 1; k >= 0; --k) {
          const float amount = column.amount_at(k);
          const bool wetted = k >= h - 1;
          if (!wetted && !source_above) break;
          if (amount <= 0.f) {
            // A gap below a source: dissolution does not jump across air.
            if (!wetted) break;
            continue;
          }
          const PigmentVoxel p = canvas.pigment(col.x, col.y, k);
          const float solubility = std::min(1.f, p.soluble / amount);
          const float binder = std::min(1.f, p.binder / amount);
          // Below the wetted surface only a voxel touching a source may
          // begin to dissolve, and a firm binder keeps it from starting.
          if (!wetted && !(rng.uniform() < 1.0 - kBelowHold * binder)) break;
          const float degree = solubility * water_factor * press_factor * (1.f - 0.5f * binder) *
                               static_cast<float>(rng.uniform(0.5, 1.5));
          if (!(degree > kThreshold) || solubility <= 0.f) {
            source_above = false;
            continue;
          }
          // Emptied (paper 3.5.1): the whole pigment leaves, every channel.
          canvas.set_pigment(col.x, col.y, k, PigmentVoxel{});
          voxels.push_back({k, p});
          report.dissolved += double(p.amount);
          source_above = true;
        }
        if (voxels.size() > first) {
          canvas.update_height(col.x, col.y);
          columns.push_back({col.x, col.y, seg.start + col.t, col.s, n, first, voxels.size() - first});
        }
      }
  }
  report.source_voxels = voxels.size();
  report.source_columns = columns.size();

  // ---- 2. transport along each source's streamline ------------------------
  // Source voxel at depth e below its column's surface, sink d steps down
  // its streamline: the distance over the surface is
  //   D(d) = e + sum over steps n = 1 .. d of sqrt(1 + (H(n) - H(n - 1))^2),
  // H the surface heights the brush left, and the weight is
  //   w(d) = retained (L + 1 - D(d))+ / sum over d of (L + 1 - D(d))+,
  // so each source gives `retained` (< 1) and the brush lifts the rest. A
  // rough surface shortens the kernel: pigment settles nearer. Past the
  // stroke's end and off the sheet the path runs on flat and its shares
  // are lost.
  const double retained = water_retained(stroke);
  const float end = line.length();
  Sinks sinks(box);
  const std::size_t steps = static_cast<std::size_t>(L) + 1;
  std::vector<int> sink_x(steps), sink_y(steps);
  std::vector<std::uint8_t> keeps(steps);
  std::vector<double> surface(steps), raw(steps);
  double dissolved_in_water = 0.0;
  for (const SourceColumn& sc : columns) {
    std::size_t hint = sc.segment;
    double along = 0.0;
    int prev_h = canvas.height(sc.x, sc.y);
    const int h0 = prev_h;
    for (std::size_t d = 0; d < steps; ++d) {
      int i = sc.x, j = sc.y;  // the source's own column at d = 0, whatever the rounding
      const float t = sc.t + static_cast<float>(d);
      if (d > 0) {
        // The streamline leaves the source column's centre. Moving that
        // centre (not the point rebuilt from t and s, whose float rounding
        // differs from column to column) gives every source on a segment
        // the same whole-column shift at step d: the sources map one to one
        // onto the sinks. At 30 degrees half the steps land exactly on a
        // column boundary, and rebuilt points sent about 1 in 8 sources to
        // the neighbouring sink, two sources onto one, more of them at some
        // offsets across the stroke than at others.
        double dx, dy;
        line.shift(sc.t, sc.s, sc.segment, double(d), hint, dx, dy);
        i = sc.x + static_cast<int>(std::floor(0.5 + dx)), j = sc.y + static_cast<int>(std::floor(0.5 + dy));
      }
      const bool on_sheet = canvas.contains(i, j);
      const int hd = on_sheet ? canvas.height(i, j) : prev_h;
      if (d > 0) along += std::sqrt(1.0 + double(hd - prev_h) * double(hd - prev_h));
      prev_h = hd;
      sink_x[d] = i, sink_y[d] = j;
      keeps[d] = on_sheet && (d == 0 || t < end);
      surface[d] = along;
    }
    for (std::size_t n = sc.first; n < sc.first + sc.count; ++n) {
      const SourceVoxel& v = voxels[n];
      const double e = std::abs(double(v.k) - double(h0));
      double norm = 0.0;
      for (std::size_t d = 0; d < steps; ++d) norm += raw[d] = std::max(0.0, double(L) + 1.0 - e - surface[d]);
      if (!(norm > 0.0)) {
        // Deeper than the kernel reaches: it settles back in its own column.
        std::fill(raw.begin(), raw.end(), 0.0);
        raw[0] = norm = 1.0;
      }
      dissolved_in_water += double(v.pigment.amount);
      for (std::size_t d = 0; d < steps; ++d) {
        if (raw[d] <= 0.0) break;  // D only grows with d
        const double w = retained * raw[d] / norm;
        if (keeps[d]) sinks.add(sink_x[d], sink_y[d], v.pigment, w);
        else report.lost += w * double(v.pigment.amount);
      }
    }
  }
  report.lifted = (1.0 - retained) * dissolved_in_water;
  sinks.settle([&](int i, int j, const Packet& p) {
    report.redeposited += deposit(canvas, i, j, p.voxel(), Fixing::Drop).placed;
  });
  return report;
}

}  // namespace pencilvox
