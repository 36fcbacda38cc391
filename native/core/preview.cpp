// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/preview.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace pencilvox {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kSun = 1.0f;      // sun irradiance (arbitrary units; the exposure normalises)
constexpr float kAmbient = 0.35f; // sky light, relative to the sun
constexpr float kShadowLight = 0.55f;  // share of the sun that still reaches shadowed relief (penumbra, bounces)
constexpr float kWhite = 0.92f;   // bare white paper maps to this linear value

const std::vector<PaperLook>& looks() {
  // Linear albedos: white drawing paper, brown kraft-like paper, warm washi.
  static const std::vector<PaperLook> l = {
      {"white", {0.92f, 0.91f, 0.88f}, 3.f},
      {"brown", {0.45f, 0.30f, 0.17f}, 3.f},
      {"washi", {0.88f, 0.84f, 0.72f}, 2.f},
  };
  return l;
}

struct Light {
  float sin_elevation, tan_elevation;
  float dx, dy;  // horizontal unit step toward the sun
};

/// The paper transfer function: occupancy to scattering, a smooth step
/// around the solid threshold so the surface reads as a surface.
float paper_ramp(float occupancy) {
  const float t = std::clamp((occupancy - 0.3f) / 0.4f, 0.f, 1.f);
  return t * t * (3.f - 2.f * t);
}

/// Reflectance and transmittance of one Kubelka-Munk layer of unit
/// thickness (DESIGN 5): a = 1 + K/S, b = sqrt(a^2 - 1),
/// c = a sinh(bS) + b cosh(bS), R = sinh(bS) / c, T = b / c.
struct Layer {
  float r, t;
};
Layer km_layer(float k, float s) {
  if (s < 1e-6f) return {0.f, std::exp(-k)};
  if (k < 1e-6f * s) return {s / (1.f + s), 1.f / (1.f + s)};  // the limit b -> 0
  const float a = 1.f + k / s, b = std::sqrt(a * a - 1.f);
  const float e = std::exp(b * s), sh = 0.5f * (e - 1.f / e), ch = 0.5f * (e + 1.f / e);
  const float c = a * sh + b * ch;
  return {sh / c, b / c};
}

/// A stack of layers seen from above: reflectance from above and below and
/// transmittance, so layers can be added underneath one at a time.
struct Stack {
  float r = 0.f, r_below = 0.f, t = 1.f;
  void add_below(const Layer& l) {
    const float d = 1.f / (1.f - r_below * l.r);
    r = r + t * t * l.r * d;
    r_below = l.r + l.t * l.t * r_below * d;
    t = t * l.t * d;
  }
};

/// Paper-only layers depend on the transfer function's value alone: tabulate.
struct PaperTable {
  static constexpr int kSize = 257;
  Layer layer[3][kSize];
  PaperTable(const PaperLook& look) {
    const float albedo[3] = {look.color.r, look.color.g, look.color.b};
    for (int ch = 0; ch < 3; ++ch) {
      const float a = std::clamp(albedo[ch], 0.001f, 0.999f);
      const float k_over_s = (1.f - a) * (1.f - a) / (2.f * a);
      for (int n = 0; n < kSize; ++n) {
        const float s = look.density * float(n) / (kSize - 1);
        layer[ch][n] = km_layer(k_over_s * s, s);
      }
    }
  }
  int index(float ramp) const { return static_cast<int>(ramp * (kSize - 1) + 0.5f); }
};

/// Kubelka-Munk reflectance of one column, linear RGB: pigment voxels are
/// layers of K = pigment_k and S = pigment_s (one voxel the unit thickness)
/// over and among the paper's layers.
void column_reflectance(const Canvas& c, int i, int j, const PaperLook& look, const PaperTable& table, float out[3]) {
  const int depth = c.paper_depth();
  const float* pulp = c.pulp_data() + c.paper_index(i, j, 0);
  const float* talc = c.talc_data() + c.paper_index(i, j, 0);
  const Canvas::PigmentColumn pig = c.pigment_column(i, j);
  int top = depth - 1;
  if (pig.amount)
    for (int k = pig.size_z - 1; k >= depth; --k)
      if (pig.amount[k] > 0.f) {
        top = k;
        break;
      }
  const float albedo[3] = {look.color.r, look.color.g, look.color.b};
  Stack stack[3];
  for (int k = top; k >= 0; --k) {
    const float ramp = k < depth ? paper_ramp(pulp[k] + talc[k]) : 0.f;
    const bool pigment = pig.amount && pig.amount[k] > 0.f;
    if (!pigment && ramp <= 0.f) continue;
    for (int ch = 0; ch < 3; ++ch) {
      if (!pigment) {
        stack[ch].add_below(table.layer[ch][table.index(ramp)]);
        continue;
      }
      const float a = std::clamp(albedo[ch], 0.001f, 0.999f);
      const float paper_s = look.density * ramp;
      const float paper_k = paper_s * (1.f - a) * (1.f - a) / (2.f * a);
      stack[ch].add_below(km_layer(paper_k + pig.k[3 * k + ch], paper_s + pig.s[3 * k + ch]));
    }
    if (stack[0].t < 1e-3f && stack[1].t < 1e-3f && stack[2].t < 1e-3f) break;  // nothing below shows
  }
  for (int ch = 0; ch < 3; ++ch) out[ch] = stack[ch].r;
}

}  // namespace

const PaperLook* find_paper_look(const std::string& name) {
  for (const auto& l : looks())
    if (l.name == name) return &l;
  return nullptr;
}

std::vector<std::string> paper_look_names() {
  std::vector<std::string> names;
  for (const auto& l : looks()) names.push_back(l.name);
  return names;
}

PreviewImage render_preview(const Canvas& c, const PreviewOptions& o) {
  const PaperLook* look = find_paper_look(o.paper);
  if (!look) throw InputError(fmt::format("--paper: unknown paper look '{}' (known: white, brown, washi)", o.paper));
  if (!(o.light_elevation_deg > 0.f && o.light_elevation_deg <= 90.f))
    throw InputError(fmt::format("--light-elevation: must be in (0, 90], got {}", o.light_elevation_deg));
  if (!std::isfinite(o.light_azimuth_deg))
    throw InputError("--light-azimuth: must be finite");
  if (o.width < 0 || o.height < 0 || o.width > 32768 || o.height > 32768)
    throw InputError(fmt::format("--size: must be within 32768 x 32768, got {} x {}", o.width, o.height));
  const int nx = c.size_x(), ny = c.size_y();
  const int width = o.width > 0 ? o.width : nx, height = o.height > 0 ? o.height : ny;

  Light light{};
  const float elevation = o.light_elevation_deg * kPi / 180.f, azimuth = o.light_azimuth_deg * kPi / 180.f;
  light.sin_elevation = std::sin(elevation);
  light.tan_elevation = std::tan(elevation);
  light.dx = std::sin(azimuth);
  light.dy = std::cos(azimuth);

  // Exposure: solid white paper under the full sun reads as white.
  const PaperTable table(*look);
  const float white_reflectance = [&] {
    PaperLook unit = *look;
    unit.color = {1.f, 1.f, 1.f};
    const PaperTable unit_table(unit);
    Stack s;
    for (int k = 0; k < std::max(1, c.paper_depth()); ++k) s.add_below(unit_table.layer[0][PaperTable::kSize - 1]);
    return s.r;
  }();
  const float full_light = kSun * light.sin_elevation + kAmbient;
  const float exposure = kWhite / std::max(white_reflectance * full_light, 1e-6f);

  // Relief shadows: the height the sun clears above each column; a column
  // whose top lies below it gets only part of the sun.
  const int reach = std::min(64, static_cast<int>(std::ceil(c.size_z() / std::max(light.tan_elevation, 1e-3f))));
  const float tallest = *std::max_element(c.height_data(), c.height_data() + std::size_t(nx) * ny);
  std::vector<float> column_rgb(std::size_t(nx) * ny * 3);
  tbb::parallel_for(tbb::blocked_range<int>(0, ny, 4), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j < rows.end(); ++j)
      for (int i = 0; i < nx; ++i) {
        float shadow = -1.f;
        const float own = c.height(i, j);
        for (int step = 1; step <= reach; ++step) {
          if (own + step * light.tan_elevation > tallest) break;  // no column further on can shade it
          const int si = static_cast<int>(std::floor(i + 0.5f + light.dx * step));
          const int sj = static_cast<int>(std::floor(j + 0.5f + light.dy * step));
          if (!c.contains(si, sj)) break;
          shadow = std::max(shadow, c.height(si, sj) - step * light.tan_elevation);
        }
        const float sun_share = c.height(i, j) >= shadow ? 1.f : kShadowLight;
        const float light_here = (kSun * sun_share * light.sin_elevation + kAmbient) * exposure;
        float* px = column_rgb.data() + (std::size_t(j) * nx + i) * 3;
        column_reflectance(c, i, j, *look, table, px);
        for (int ch = 0; ch < 3; ++ch) px[ch] *= light_here;
      }
  });

  // Box filter to the requested size; scanline 0 is the far edge (y = max).
  PreviewImage img;
  img.width = width;
  img.height = height;
  img.rgb.assign(std::size_t(width) * height * 3, 0.f);
  tbb::parallel_for(tbb::blocked_range<int>(0, height, 4), [&](const tbb::blocked_range<int>& rows) {
    for (int row = rows.begin(); row < rows.end(); ++row) {
      const int py = height - 1 - row;  // pixel row in sheet orientation
      const int j0 = static_cast<int>(std::floor(double(py) * ny / height));
      const int j1 = std::max(j0 + 1, static_cast<int>(std::floor(double(py + 1) * ny / height)));
      for (int px = 0; px < width; ++px) {
        const int i0 = static_cast<int>(std::floor(double(px) * nx / width));
        const int i1 = std::max(i0 + 1, static_cast<int>(std::floor(double(px + 1) * nx / width)));
        float sum[3] = {0.f, 0.f, 0.f};
        int count = 0;
        for (int j = j0; j < std::min(j1, ny); ++j)
          for (int i = i0; i < std::min(i1, nx); ++i, ++count)
            for (int ch = 0; ch < 3; ++ch) sum[ch] += column_rgb[(std::size_t(j) * nx + i) * 3 + ch];
        for (int ch = 0; ch < 3; ++ch)
          img.rgb[(std::size_t(row) * width + px) * 3 + ch] = count ? sum[ch] / count : 0.f;
      }
    }
  });
  return img;
}

}  // namespace pencilvox
