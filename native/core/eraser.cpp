// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eraser.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/accessibility.h"

namespace pencilvox {

float eraser_probe_radius(const EraserPats& e) {
  if (e.probe_radius > 0.f) return e.probe_radius;
  // A hard eraser bridges the grain like a wide lead (12 voxels); a soft one
  // pressed firmly reaches down into it (2 voxels).
  return 2.f + 10.f * (1.f - e.softness) * (1.f - 0.6f * e.pressure);
}

float eraser_thickness(const EraserPats& e) { return 2.5f * e.pressure * (0.4f + 0.6f * e.softness); }

EraserPats parse_eraser(const Json& spec, const std::string& path) {
  JsonObjectReader r(spec, path);
  r.string("tool", "eraser");
  EraserPats e;
  const bool has_center = r.has("center"), has_points = r.has("points");
  if (has_center == has_points) fail_at(path, "give either 'center' ([x, y], one pat) or 'points' (an eraser stroke)");
  const auto axes = r.numbers("axes", 2, Range::half_open(0, 4096));
  e.axis_a = static_cast<float>(axes[0]);
  e.axis_b = static_cast<float>(axes[1]);
  e.angle_deg = static_cast<float>(r.number("angle_deg", 0.0, Range::closed(-360, 360)));
  e.softness = static_cast<float>(r.number("softness", 0.5, Range::closed(0, 1)));
  e.pressure = static_cast<float>(r.number("pressure", 0.5, Range::closed(0, 1)));
  e.probe_radius = static_cast<float>(r.number("probe_radius", 0.0, Range::closed(0, 256)));
  if (has_center) {
    const auto c = r.numbers("center", 2, Range::closed(-1e6, 1e6));
    e.centers.emplace_back(static_cast<float>(c[0]), static_cast<float>(c[1]));
    if (r.has("spacing")) fail_at(r.field_path("spacing"), "only an eraser stroke ('points') has a spacing");
  } else {
    const double spacing = r.number("spacing", std::min(axes[0], axes[1]), Range::half_open(0, 4096));
    const Json& points = r.raw("points");
    const std::string pp = r.field_path("points");
    if (!points.is_array() || points.size() < 2)
      fail_at(pp, fmt::format("an eraser stroke needs at least 2 points, got {}",
                              points.is_array() ? std::to_string(points.size()) : "no array"));
    std::vector<std::pair<double, double>> pts;
    for (std::size_t n = 0; n < points.size(); ++n) {
      const std::string at = fmt::format("{}[{}]", pp, n);
      if (!points[n].is_array() || points[n].size() != 2) fail_at(at, "must be [x, y]");
      pts.emplace_back(check_number(points[n][0], at + "[0]", Range::closed(-1e6, 1e6)),
                       check_number(points[n][1], at + "[1]", Range::closed(-1e6, 1e6)));
    }
    // Pats every `spacing` along the polyline, the first at its start.
    double carried = 0.0;
    e.centers.emplace_back(static_cast<float>(pts[0].first), static_cast<float>(pts[0].second));
    for (std::size_t n = 0; n + 1 < pts.size(); ++n) {
      const double dx = pts[n + 1].first - pts[n].first, dy = pts[n + 1].second - pts[n].second;
      const double len = std::hypot(dx, dy);
      double at = spacing - carried;
      for (; at <= len; at += spacing) {
        if (e.centers.size() >= 100000) fail_at(r.field_path("spacing"), "too small: more than 100000 pats");
        e.centers.emplace_back(static_cast<float>(pts[n].first + dx * at / len),
                               static_cast<float>(pts[n].second + dy * at / len));
      }
      carried = len - (at - spacing);
    }
  }
  r.done();
  return e;
}

EraserReport apply_eraser(Canvas& canvas, const EraserPats& e, float tolerance) {
  EraserReport report;
  const float radius = eraser_probe_radius(e);
  const float thickness = eraser_thickness(e);
  const float angle = e.angle_deg * 3.14159265358979f / 180.f;
  const float ca = std::cos(angle), sa = std::sin(angle);
  const float reach = std::max(e.axis_a, e.axis_b);
  for (const auto& [cx, cy] : e.centers) {
    ++report.pats;
    const Rect box{static_cast<int>(std::floor(cx - reach)), static_cast<int>(std::floor(cy - reach)),
                   static_cast<int>(std::ceil(cx + reach)) + 1, static_cast<int>(std::ceil(cy + reach)) + 1};
    // Accessibility as the pat comes down, on the current height field.
    const OdaField oda = compute_oda({canvas.height_data(), canvas.size_x(), canvas.size_y()}, box, radius);
    for (int j = oda.rect.y0; j < oda.rect.y1; ++j)
      for (int i = oda.rect.x0; i < oda.rect.x1; ++i) {
        const float px = i + 0.5f - cx, py = j + 0.5f - cy;
        const float u = (px * ca + py * sa) / e.axis_a, v = (-px * sa + py * ca) / e.axis_b;
        const float rim = u * u + v * v;
        if (rim >= 1.f) continue;
        ++report.footprint_columns;
        if (oda.at(i, j) >= tolerance) continue;
        const Canvas::PigmentColumn column = canvas.pigment_column(i, j);
        if (!column.amount) continue;
        ++report.touched_columns;
        // The pat presses hardest at its centre and fades to nothing at the rim.
        float left = thickness * (1.f - rim);
        for (int k = column.size_z - 1; k >= 0 && left > 0.f; --k) {
          const PigmentVoxel p = canvas.pigment(i, j, k);
          if (p.amount <= 0.f) continue;
          const float take = std::min(p.amount, left);
          const float rest = p.amount - take;
          const float keep = rest / p.amount;  // K and S leave with the amount
          PigmentVoxel kept = p.scaled(keep);
          kept.amount = rest;
          canvas.set_pigment(i, j, k, kept);
          // The ledger counts what the voxel actually lost, so the canvas
          // total falls by exactly `removed`.
          report.removed += double(p.amount) - double(rest);
          left -= take;
        }
        canvas.update_height(i, j);
      }
  }
  return report;
}

}  // namespace pencilvox
