// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/pencil.h"

#include <algorithm>
#include <cmath>

#include "core/accessibility.h"
#include "core/fixing.h"
#include "core/stroke_lanes.h"

namespace pencilvox {

namespace {

// The model's constants, in pigment amount (voxel volume fractions). They set
// how much a medium stroke lays down; the parameters scale them.
constexpr float kPeel = 0.5f;          // shaved at one convex edge, full pressure, softest lead
constexpr float kLump = 0.08f;         // size of one shaving lump
constexpr float kScatterMean = 1.5f;   // mean distance (voxels) shavings travel behind the edge
constexpr float kScatterSide = 0.7f;   // sideways spread of shavings (standard deviation)
constexpr float kAdhesion = 1.5f;      // laid per accessible column, full pressure, talc top
constexpr float kTapLength = 2.f;      // voxels: a shorter stroke is a tap (a dot), not a drag

/// Softness of the lead: how readily it gives pigment.
float softness(const Pencil& p) { return 1.f - 0.75f * static_cast<float>(p.hardness); }

float polyline_length(const std::vector<StrokePoint>& pts) {
  double length = 0;
  for (std::size_t n = 0; n + 1 < pts.size(); ++n) length += std::hypot(pts[n + 1].x - pts[n].x, pts[n + 1].y - pts[n].y);
  return static_cast<float>(length);
}

/// The point at half the polyline's length and the points' mean pressure.
StrokePoint tap_centre(const std::vector<StrokePoint>& pts, float length) {
  double pressure = 0;
  for (const StrokePoint& p : pts) pressure += p.pressure;
  StrokePoint c{pts[0].x, pts[0].y, static_cast<float>(pressure / static_cast<double>(pts.size()))};
  float left = 0.5f * length;
  for (std::size_t n = 0; n + 1 < pts.size() && left > 0.f; ++n) {
    const float seg = std::hypot(pts[n + 1].x - pts[n].x, pts[n + 1].y - pts[n].y);
    const float f = seg > left ? left / seg : 1.f;
    c.x = pts[n].x + f * (pts[n + 1].x - pts[n].x), c.y = pts[n].y + f * (pts[n + 1].y - pts[n].y);
    left -= seg;
  }
  return c;
}

}  // namespace

PencilReport apply_pencil(Canvas& canvas, const PencilStroke& stroke, const Pencil& pencil, float tolerance, Rng& rng) {
  PencilReport report;
  if (stroke.points.empty()) return report;
  const float radius = 0.5f * stroke.width;
  const float soft = softness(pencil);
  const float binder = 0.3f + 0.7f * static_cast<float>(pencil.binder);
  const PigmentVoxel unit = unit_pigment(pencil);
  // The mechanism picks the fixing operator (ARCHITECTURE 4.3): a shaving
  // is a loose crumb that falls onto whatever lies below it (drop), while
  // pigment pressed off by adhesion sticks where the lead first meets talc or
  // pigment, on top or beside (attach).
  auto place = [&](int i, int j, float amount, Fixing fixing) {
    report.deposited += deposit(canvas, i, j, unit.scaled(amount), fixing).placed;
  };
  // Adhesion: talc and pigment on top of the column accept the lead's pigment.
  auto adhere = [&](int i, int j, float pressure) {
    const int h = canvas.height(i, j);
    if (h == 0) return;
    const float occupancy = canvas.occupancy(i, j, h - 1);
    const float accepting = (canvas.talc(i, j, h - 1) + canvas.pigment(i, j, h - 1).amount) / std::max(occupancy, 1e-6f);
    const float layer = kAdhesion * pressure * binder * soft * std::min(accepting, 1.f) *
                        static_cast<float>(rng.uniform(0.5, 1.5));
    if (layer <= 0.f) return;
    place(i, j, layer, Fixing::Attach);
    report.adhered += layer;
  };

  const float length = polyline_length(stroke.points);
  if (stroke.points.size() == 1 || length < kTapLength) {
    // A tap: the lead set down and lifted. Its round footprint, pressed
    // hardest at the centre, lays pigment by adhesion alone (nothing is
    // dragged over an edge, so nothing is peeled), on every accessible column.
    const StrokePoint c = tap_centre(stroke.points, length);
    const DotFootprint fp = dot_footprint(c.x, c.y, stroke.width, canvas.size_x(), canvas.size_y());
    report.footprint_columns += fp.columns.size();
    report.clipped_columns += fp.clipped;
    if (fp.columns.empty()) return report;
    const OdaField oda = compute_oda({canvas.height_data(), canvas.size_x(), canvas.size_y()}, fp.bounds, radius);
    for (const DotColumn& col : fp.columns) {
      if (!(oda.at(col.x, col.y) < tolerance)) continue;
      ++report.accessible_columns;
      // (to nothing half a voxel past the rim: a dot narrower than a voxel still marks its column)
      const float across = col.r / (radius + 0.5f);
      adhere(col.x, col.y, c.pressure * std::sqrt(std::max(0.f, 1.f - across * across)));
    }
    return report;
  }

  for (std::size_t seg = 0; seg + 1 < stroke.points.size(); ++seg) {
    const StrokePoint& a = stroke.points[seg];
    const StrokePoint& b = stroke.points[seg + 1];
    const SegmentFootprint fp = segment_footprint(a.x, a.y, b.x, b.y, stroke.width, canvas.size_x(), canvas.size_y());
    report.footprint_columns += fp.columns;
    report.clipped_columns += fp.clipped;
    if (fp.columns == 0) continue;
    // Accessibility on the height field as the segment starts.
    const OdaField oda = compute_oda({canvas.height_data(), canvas.size_x(), canvas.size_y()}, fp.bounds, radius);
    const float nx = -fp.vy, ny = fp.vx;
    for (const auto& lane : fp.lanes) {
      bool previous_accessible = true;  // the lead arrives from outside: no edge at the lane's start
      int run = 0;
      for (const LaneColumn& col : lane) {
        const bool accessible = oda.at(col.x, col.y) < tolerance;
        if (!accessible) {
          previous_accessible = false;
          run = 0;
          continue;
        }
        ++report.accessible_columns;
        ++run;
        // The lead is round: it presses hardest on its axis and not at all at
        // its rim, which gives the stroke its soft edges.
        const float across = 2.f * col.s / stroke.width;
        const float pressure = (a.pressure + (b.pressure - a.pressure) * (col.t / fp.length)) *
                               std::sqrt(std::max(0.f, 1.f - across * across));
        if (!previous_accessible) {
          // Convex edge: shavings scattered mainly against the stroke.
          ++report.convex_edges;
          const float shaved = kPeel * pressure * soft * static_cast<float>(rng.uniform(0.5, 1.5));
          const int lumps = std::max(1, static_cast<int>(std::lround(shaved / kLump)));
          for (int n = 0; n < lumps; ++n) {
            const float back = 0.5f + static_cast<float>(-std::log(1.0 - rng.uniform())) * kScatterMean;
            const float side = static_cast<float>(rng.normal()) * kScatterSide;
            const float x = col.x + 0.5f - fp.vx * back + nx * side;
            const float y = col.y + 0.5f - fp.vy * back + ny * side;
            // Shavings that would fly off the sheet land on its edge: never lost.
            const int i = std::clamp(static_cast<int>(std::floor(x)), 0, canvas.size_x() - 1);
            const int j = std::clamp(static_cast<int>(std::floor(y)), 0, canvas.size_y() - 1);
            place(i, j, shaved / lumps, Fixing::Drop);
          }
          report.peeled += shaved;
        }
        previous_accessible = true;
        if (run < 2) continue;
        adhere(col.x, col.y, pressure);
      }
    }
  }
  return report;
}

}  // namespace pencilvox
