// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include "core/pencil_stroke.h"

namespace pencilvox {

std::vector<StrokePoint> parse_stroke_points(JsonObjectReader& r, float pressure) {
  if (!r.has("points")) fail_at(r.path(), "missing field 'points'");
  const Json& points = r.raw("points");
  const std::string pp = r.field_path("points");
  if (!points.is_array()) fail_at(pp, "must be an array of [x, y] or [x, y, pressure]");
  if (points.size() < 2) fail_at(pp, fmt::format("a stroke needs at least 2 points, got {}", points.size()));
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

}  // namespace pencilvox
