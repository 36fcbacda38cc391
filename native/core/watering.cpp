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
// Below a source, the next voxel's degree is held back by its binder: at
// binder 1 it is halved.
constexpr float kBelowHold = 0.5f;

/// The polyline by arc length: where the sink at arc length t and offset s lies.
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
  /// Segment holding arc length t (t in [0, length)), from a hint that only grows.
  std::size_t find(float t, std::size_t hint) const {
    while (hint + 1 < segments_.size() && t >= segments_[hint + 1].start) ++hint;
    return hint;
  }

 private:
  std::vector<Segment> segments_;
  float length_ = 0.f;
};

/// One footprint column that gave pigment to the water, binned on the
/// stroke's lattice: arc-length bin [bin, bin + 1) of lane `lane`.
struct Source {
  int bin, lane;
  PigmentVoxel dissolved;
};

/// A pigment packet in double, for running sums that must not drift.
struct Packet {
  static constexpr int kChannels = 9;
  double v[kChannels] = {};
  void add(const PigmentVoxel& p, double f) {
    const float in[kChannels] = {p.amount, p.k.r, p.k.g, p.k.b, p.s.r, p.s.g, p.s.b, p.soluble, p.binder};
    for (int c = 0; c < kChannels; ++c) v[c] += f * in[c];
  }
  void add(const Packet& p, double f) {
    for (int c = 0; c < kChannels; ++c) v[c] += f * p.v[c];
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
  Sinks(Rect box) : box_(box), slot_(std::size_t(std::max(0, box.width())) * std::max(0, box.height()), -1) {}
  void add(int i, int j, const PigmentVoxel& p) {
    PigmentVoxel* at = nullptr;
    if (box_.contains(i, j)) {
      int& slot = slot_[std::size_t(j - box_.y0) * box_.width() + (i - box_.x0)];
      if (slot < 0) {
        slot = static_cast<int>(packets_.size());
        packets_.push_back({});
      }
      at = &packets_[static_cast<std::size_t>(slot)];
    } else {
      at = &outside_[{j, i}];  // only at a corner's rounding: rare
    }
    *at += p;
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
  std::vector<PigmentVoxel> packets_;
  std::map<std::pair<int, int>, PigmentVoxel> outside_;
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

float water_probe_radius(const WaterStroke& w) {
  return w.probe_radius > 0.f ? w.probe_radius : 0.5f * w.thickness;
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
  const float radius = water_probe_radius(stroke);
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
  std::vector<Source> sources;
  const float water_factor = 0.5f + stroke.water;
  const int lanes_total = std::max(1, static_cast<int>(std::ceil(stroke.width)));
  for (std::size_t n = 0; n < footprints.size(); ++n) {
    const SegmentFootprint& fp = footprints[n];
    const auto& seg = line.segments()[n];
    report.clipped_columns += fp.clipped;
    if (fp.columns == 0) continue;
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
        PigmentVoxel taken;
        bool source_above = false;
        for (int k = column.size_z - 1; k >= 0; --k) {
          const float amount = column.amount[k];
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
          float degree = solubility * water_factor * press_factor * (1.f - 0.5f * binder) *
                         static_cast<float>(rng.uniform(0.5, 1.5));
          if (!wetted) degree *= 1.f - kBelowHold * binder;
          if (!(degree > kThreshold) || solubility <= 0.f) {
            source_above = false;
            continue;
          }
          // The soluble share leaves with its K, S, solubility and binder.
          // What the voxel keeps is computed first and what it loses is the
          // difference, so the ledger counts exactly what left the canvas.
          const PigmentVoxel kept = solubility >= 1.f ? PigmentVoxel{} : p.scaled(1.f - solubility);
          canvas.set_pigment(col.x, col.y, k, kept);
          PigmentVoxel gone = p;
          gone -= kept;
          taken += gone;
          report.dissolved += double(p.amount) - double(kept.amount);
          ++report.source_voxels;
          source_above = true;
        }
        if (taken.amount > 0.f) {
          canvas.update_height(col.x, col.y);
          const int lane = std::min(lanes_total - 1, static_cast<int>(std::floor(col.s + 0.5f * stroke.width)));
          sources.push_back({static_cast<int>(std::floor(seg.start + col.t)), std::max(0, lane), taken});
        }
      }
  }

  // ---- 2. transport along the streamline ---------------------------------
  // Weights fall linearly with the source-to-sink distance d = 0 .. L,
  //   w(d) = c (L + 1 - d),  c = retained / sum(L + 1 - d),
  // so each source gives `retained` of its pigment and the brush lifts the
  // rest. On one lane the sinks are the convolution of the binned sources
  // with w, computed with two running sums (window sum S1 and the
  // distance-weighted S2: out = c ((L + 1) S1 - S2)) in O(bins), not O(bins L).
  const double retained = water_retained(stroke);
  const double c = retained / (double(L + 1) * double(L + 2) / 2.0);
  const int lanes = lanes_total;
  const float half = 0.5f * stroke.width;
  // Bin m's sink sits at arc length m + 0.5: the last bin before the end.
  const int last_bin = static_cast<int>(std::ceil(line.length() - 0.5f)) - 1;
  std::vector<std::vector<const Source*>> by_lane(static_cast<std::size_t>(lanes));
  double dissolved_in_water = 0.0;
  for (const Source& s : sources) {
    by_lane[static_cast<std::size_t>(s.lane)].push_back(&s);
    dissolved_in_water += double(s.dissolved.amount);
  }
  Sinks sinks(box);
  const auto& segs = line.segments();
  double carried = 0.0;  // what reached sinks on the sheet before the end
  std::vector<Packet> binned;
  for (int lane = 0; lane < lanes; ++lane) {
    const auto& list = by_lane[static_cast<std::size_t>(lane)];
    if (list.empty()) continue;
    int b0 = list.front()->bin, b1 = b0;
    for (const Source* s : list) b0 = std::min(b0, s->bin), b1 = std::max(b1, s->bin);
    const int end = std::min(b1 + L, last_bin);  // sinks beyond are past the stroke's end
    binned.assign(static_cast<std::size_t>(b1 - b0 + 1), Packet{});
    for (const Source* s : list) binned[static_cast<std::size_t>(s->bin - b0)].add(s->dissolved, 1.0);
    const float offset = static_cast<float>(lane) + 0.5f - half;  // the lane's centre line
    Packet s1, s2;
    std::size_t at = 0;
    for (int m = b0; m <= end; ++m) {
      // Slide the window [m - L, m] one bin on.
      if (m > b0) {
        s2.add(s1, 1.0);
        if (m - L - 1 >= b0) s2.add(binned[static_cast<std::size_t>(m - L - 1 - b0)], -double(L + 1));
        if (m - L - 1 >= b0) s1.add(binned[static_cast<std::size_t>(m - L - 1 - b0)], -1.0);
      }
      if (m <= b1) s1.add(binned[static_cast<std::size_t>(m - b0)], 1.0);
      Packet out;
      out.add(s1, c * double(L + 1));
      out.add(s2, -c);
      if (!(out.v[0] > 0.0)) continue;
      const float t = static_cast<float>(m) + 0.5f;
      at = line.find(t, at);
      const auto& seg = segs[at];
      const float u = t - seg.start;
      const float x = seg.ax + seg.vx * u - seg.vy * offset, y = seg.ay + seg.vy * u + seg.vx * offset;
      const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
      if (!canvas.contains(i, j)) continue;  // off the sheet: lost
      const PigmentVoxel share = out.voxel();
      carried += double(share.amount);
      sinks.add(i, j, share);
    }
  }
  report.lifted = (1.0 - retained) * dissolved_in_water;
  report.lost = retained * dissolved_in_water - carried;
  sinks.settle([&](int i, int j, const PigmentVoxel& p) {
    report.redeposited += deposit(canvas, i, j, p, Fixing::Drop).placed;
  });
  return report;
}

}  // namespace pencilvox
