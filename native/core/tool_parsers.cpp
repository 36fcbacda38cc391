// SPDX-License-Identifier: GPL-3.0-or-later
// The tools' JSON, read into the sub-models' plain parameters. These parsers
// belong to the document layer so that the sub-models know nothing of JSON.
#include "core/tool_parsers.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"

namespace pencilvox {

namespace {

/// Parses the operation's `points`: at least `min_points` of [x, y] or
/// [x, y, pressure], pressure in [0, 1] defaulting to `pressure`.
std::vector<StrokePoint> parse_stroke_points(JsonObjectReader& r, float pressure, std::size_t min_points) {
  if (!r.has("points")) fail_at(r.path(), "missing field 'points'");
  const Json& points = r.raw("points");
  const std::string pp = r.field_path("points");
  if (!points.is_array()) fail_at(pp, "must be an array of [x, y] or [x, y, pressure]");
  if (points.size() < min_points)
    fail_at(pp, fmt::format("a stroke needs at least {} point{}, got {}", min_points, min_points == 1 ? "" : "s",
                            points.size()));
  std::vector<StrokePoint> out;
  out.reserve(points.size());
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Json& p = points[n];
    const std::string at = fmt::format("{}[{}]", pp, n);
    if (!p.is_array() || p.size() < 2 || p.size() > 3) fail_at(at, "must be [x, y] or [x, y, pressure]");
    const double x = check_number(p[0], at + "[0]", Range::closed(-1e6, 1e6));
    const double y = check_number(p[1], at + "[1]", Range::closed(-1e6, 1e6));
    const double q = p.size() == 3 ? check_number(p[2], at + "[2]", Range::closed(0, 1)) : pressure;
    out.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(q)});
  }
  return out;
}

}  // namespace

PencilStroke parse_pencil_stroke(const Json& spec, const std::string& path, const std::map<std::string, Pencil>& pencils) {
  JsonObjectReader r(spec, path);
  r.string("tool", "pencil");
  PencilStroke s;
  const auto name = r.optional_string("pencil");
  if (!name) fail_at(path, "missing field 'pencil' (the name of one of the document's pencils)");
  if (!pencils.count(*name)) {
    std::string known;
    for (const auto& [n, p] : pencils) known += (known.empty() ? "" : ", ") + n;
    fail_at(r.field_path("pencil"), fmt::format("unknown pencil '{}' (defined: {})", *name, known.empty() ? "none" : known));
  }
  s.pencil = *name;
  s.width = static_cast<float>(r.number("width", 8.0, Range::half_open(0, 512)));
  const float pressure = static_cast<float>(r.number("pressure", 0.5, Range::closed(0, 1)));
  // `attach` once chose the fixing operator per lump at random; the mechanism
  // chooses it now (ARCHITECTURE 4.3). Older documents keep their field: it
  // is still checked, and has no effect.
  r.number("attach", 0.5, Range::closed(0, 1));
  s.points = parse_stroke_points(r, pressure, 1);  // one point: a tap (ARCHITECTURE 4.3)
  r.done();
  return s;
}

WaterStroke parse_water_stroke(const Json& spec, const std::string& path) {
  JsonObjectReader r(spec, path);
  r.string("tool", "water");
  WaterStroke w;
  w.width = static_cast<float>(r.number("width", w.width, Range::half_open(0, 512)));
  w.thickness = static_cast<float>(r.number("thickness", w.thickness, Range::half_open(0, 512)));
  w.probe_radius = static_cast<float>(r.number("probe_radius", 0.0, Range::closed(0, 256)));
  w.water = static_cast<float>(r.number("water", w.water, Range::closed(0, 1)));
  w.speed = static_cast<float>(r.number("speed", w.speed, Range::closed(0, 1)));
  w.kernel_length = static_cast<float>(r.number("kernel_length", w.kernel_length, Range::closed(0, 4096)));
  const float pressure = static_cast<float>(r.number("pressure", 0.5, Range::closed(0, 1)));
  w.points = parse_stroke_points(r, pressure, 2);
  r.done();
  return w;
}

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
  const float pressure = static_cast<float>(r.number("pressure", 0.5, Range::closed(0, 1)));
  e.probe_radius = static_cast<float>(r.number("probe_radius", 0.0, Range::closed(0, 256)));
  if (has_center) {
    const auto c = r.numbers("center", 2, Range::closed(-1e6, 1e6));
    e.pats.push_back({static_cast<float>(c[0]), static_cast<float>(c[1]), pressure});
    if (r.has("spacing")) fail_at(r.field_path("spacing"), "only an eraser stroke ('points') has a spacing");
  } else {
    const double spacing = r.number("spacing", std::min(axes[0], axes[1]), Range::half_open(0, 4096));
    // Points are [x, y] or [x, y, pressure], like a pencil's: a pat takes the
    // pressure of its place on the polyline, interpolated between its points.
    const std::vector<StrokePoint> pts = parse_stroke_points(r, pressure, 2);
    // Pats every `spacing` along the polyline, the first at its start.
    double carried = 0.0;
    e.pats.push_back({pts[0].x, pts[0].y, pts[0].pressure});
    for (std::size_t n = 0; n + 1 < pts.size(); ++n) {
      const StrokePoint &a = pts[n], &b = pts[n + 1];
      const double dx = double(b.x) - a.x, dy = double(b.y) - a.y;
      const double len = std::hypot(dx, dy);
      double at = spacing - carried;
      for (; at <= len; at += spacing) {
        if (e.pats.size() >= 100000) fail_at(r.field_path("spacing"), "too small: more than 100000 pats");
        const double f = at / len;
        e.pats.push_back({static_cast<float>(a.x + dx * f), static_cast<float>(a.y + dy * f),
                          static_cast<float>(a.pressure + (double(b.pressure) - a.pressure) * f)});
      }
      carried = len - (at - spacing);
    }
  }
  r.done();
  return e;
}

}  // namespace pencilvox
