// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/preview.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace pencilvox {

namespace {

constexpr float kPi = 3.14159265358979f;
// A stack whose transmittance is below this hides what lies below: light
// that reaches a layer under it and comes back is dimmed by t^2 < 1e-3.
constexpr float kOpaque = 0.0316f;

/// Reflectance and transmittance of one Kubelka-Munk layer of unit
/// thickness (ARCHITECTURE 5): a = 1 + K/S, b = sqrt(a^2 - 1),
/// c = a sinh(bS) + b cosh(bS), R = sinh(bS) / c, T = b / c.
struct Layer {
  float r, t;
};
Layer km_layer(float k, float s) {
  if (s < 1e-6f) return {0.f, std::exp(-k)};
  if (k < 1e-6f * s) return {s / (1.f + s), 1.f / (1.f + s)};  // the limit b -> 0
  const float a = 1.f + k / s, b = std::sqrt(a * a - 1.f), x = b * s;
  if (x > 20.f) {  // sinh = cosh = e^x / 2 to float precision; e^x would overflow for dark pigment
    const float d = 1.f / (a + b);
    return {d, 2.f * b * std::exp(-x) * d};
  }
  const float e = std::exp(x), sh = 0.5f * (e - 1.f / e), ch = 0.5f * (e + 1.f / e);
  const float c = 1.f / (a * sh + b * ch);
  return {sh * c, b * c};
}

/// The paper's optics by occupancy, for one look and solid threshold: the
/// Kubelka-Munk S and K of a voxel of paper (to mix with pigment) and the
/// half-voxel layer it makes on its own (paper-only sub-layers are a table
/// look-up).
struct PaperOptics {
  static constexpr int kBins = 1024;  // occupancy steps of 1/1023
  float s[kBins];
  float k[3][kBins];
  Layer layer[kBins][3], half_layer[kBins][3];
  PaperOptics(const PaperLook& look, float threshold) {
    const float ratio[3] = {km_ratio(look.color.r), km_ratio(look.color.g), km_ratio(look.color.b)};
    for (int n = 0; n < kBins; ++n) {
      const float occupancy = float(n) / (kBins - 1);
      s[n] = 0.75f * look.optical_depth(occupancy, threshold);  // S = 3/4 sigma_s
      for (int ch = 0; ch < 3; ++ch) {
        k[ch][n] = ratio[ch] * s[n];  // K / S of the look's color
        layer[n][ch] = km_layer(k[ch][n], s[n]);
        half_layer[n][ch] = km_layer(0.5f * k[ch][n], 0.5f * s[n]);
      }
    }
  }
  static int bin(float occupancy) {
    return std::clamp(static_cast<int>(occupancy * (kBins - 1) + 0.5f), 0, kBins - 1);
  }
};

/// The voxels around one column as Cycles reconstructs them (ARCHITECTURE 6).
/// Cycles samples the grids trilinearly between voxel centres, so within a
/// column's footprint pigment and paper of the neighbouring columns and
/// layers blend in, and pigment shares its voxel with the paper there: one
/// medium whose K and S are the sums of both (Duncan's mixing rule, as
/// Cycles adds the coefficients). A column is seen as four sub-columns at
/// (+-1/4, +-1/4) voxel, each a stack of half-voxel sub-layers at +-1/4 in z,
/// every value trilinear there; its reflectance is their mean. Outside the
/// sheet and below it is empty, as in Cycles.
class Reconstruction {
 public:
  Reconstruction(const Canvas& c, const PaperOptics& optics) : c_(c), po_(optics), depth_(c.paper_depth()) {
    const std::size_t n = std::size_t(c.size_z()) + 2;
    occ_.resize(n), k_.resize(3 * n), s_.resize(3 * n);
  }

  /// Linear RGB reflectance of column (i, j). `fine`: the mean of the four
  /// sub-columns; otherwise one column of the footprint's mean values (the
  /// trilinear interpolant averaged over the column: weights 1/8, 3/4, 1/8
  /// per axis), for images with fewer pixels than columns, where the box
  /// filter averages neighbouring columns anyway: four times cheaper.
  void reflectance(int i, int j, bool fine, float out[3]) {
    int top = -1;  // highest layer with anything in the 3 x 3 neighbourhood
    bool pigment = false;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        if (!c_.contains(i + di, j + dj)) continue;
        top = std::max(top, depth_ - 1);
        const Canvas::PigmentColumn p = c_.pigment_column(i + di, j + dj);
        if (!p.amount) continue;
        for (int k = p.z_end - 1; k >= p.z_begin; --k)
          if (p.amount_at(k) > 0.f) {
            top = std::max(top, k), pigment = true;
            break;
          }
      }
    out[0] = out[1] = out[2] = 0.f;
    if (top < 0) return;
    // The layer above the top gets a quarter of it in its lower half.
    const int layers = std::min(top + 2, c_.size_z());
    auto add = [&](const Tap* taps, int n, float share) {
      gather(i, j, taps, n, layers, pigment);
      float r[3];
      if (pigment)
        fine ? stack<true, true>(layers, r) : stack<true, false>(layers, r);
      else
        fine ? stack<false, true>(layers, r) : stack<false, false>(layers, r);
      out[0] += share * r[0], out[1] += share * r[1], out[2] += share * r[2];
    };
    if (!fine) {
      static constexpr float e = 1.f / 8, m = 3.f / 4;
      static constexpr Tap mean[9] = {{0, 0, m * m},   {-1, 0, e * m}, {1, 0, e * m}, {0, -1, e * m}, {0, 1, e * m},
                                      {-1, -1, e * e}, {1, -1, e * e}, {-1, 1, e * e}, {1, 1, e * e}};
      add(mean, 9, 1.f);
      return;
    }
    for (int dx = -1; dx <= 1; dx += 2)
      for (int dy = -1; dy <= 1; dy += 2) {
        const Tap sub[4] = {{0, 0, 9.f / 16}, {dx, 0, 3.f / 16}, {0, dy, 3.f / 16}, {dx, dy, 1.f / 16}};
        add(sub, 4, 0.25f);
      }
  }

 private:
  /// A column (i + di, j + dj) and its weight in a blend.
  struct Tap {
    int di, dj;
    float w;
  };
  /// The weighted sum of the taps' columns for layers [0, layers), into
  /// occ_, k_, s_ shifted by one (index 0 is the empty layer below the sheet).
  void gather(int i, int j, const Tap* taps, int count, int layers, bool pigment) {
    std::fill(occ_.begin(), occ_.begin() + layers + 2, 0.f);
    if (pigment) {
      std::fill(k_.begin(), k_.begin() + 3 * (layers + 2), 0.f);
      std::fill(s_.begin(), s_.begin() + 3 * (layers + 2), 0.f);
    }
    for (int n = 0; n < count; ++n) {
      const int ci = i + taps[n].di, cj = j + taps[n].dj;
      const float w = taps[n].w;
      if (!c_.contains(ci, cj)) continue;
      const float* paper = paper_occupancy(ci) + std::size_t(cj) * depth_;
      for (int k = 0; k < std::min(depth_, layers); ++k) occ_[k + 1] += w * paper[k];
      if (!pigment) continue;
      const Canvas::PigmentColumn p = c_.pigment_column(ci, cj);
      if (!p.amount) continue;
      for (int k = p.z_begin; k < std::min(p.z_end, layers); ++k) {
        const int n = k - p.z_begin;
        if (p.amount[n] == 0.f) continue;
        for (int ch = 0; ch < 3; ++ch) {
          k_[3 * (k + 1) + ch] += w * p.k[3 * n + ch];
          s_[3 * (k + 1) + ch] += w * p.s[3 * n + ch];
        }
      }
    }
  }

  /// Kubelka-Munk stacking of the sub-layers from the top down (ARCHITECTURE
  /// 5): R = R1 + T1^2 R2 / (1 - R1 R2) seen from above; r_below is the
  /// stack's reflectance from below, to add the next layer.
  template <bool kPigment, bool kHalves>
  void stack(int layers, float out[3]) const {
    float r[3] = {0.f, 0.f, 0.f}, r_below[3] = {0.f, 0.f, 0.f}, t[3] = {1.f, 1.f, 1.f};
    auto add_below = [&](const Layer* l) {
      // One division for the three channels' 1 / (1 - R1 R2).
      const float q0 = 1.f - r_below[0] * l[0].r, q1 = 1.f - r_below[1] * l[1].r, q2 = 1.f - r_below[2] * l[2].r;
      const float inv = 1.f / (q0 * q1 * q2);
      const float d[3] = {q1 * q2 * inv, q0 * q2 * inv, q0 * q1 * inv};
      for (int ch = 0; ch < 3; ++ch) {
        r[ch] += t[ch] * t[ch] * l[ch].r * d[ch];
        r_below[ch] = l[ch].r + l[ch].t * l[ch].t * r_below[ch] * d[ch];
        t[ch] *= l[ch].t * d[ch];
      }
    };
    // kHalves: two half-voxel sub-layers per voxel at +-1/4 (3/4 own, 1/4
    // the neighbour); else one layer of the voxel's mean (1/8, 3/4, 1/8).
    constexpr int kSubs = kHalves ? 2 : 1;
    constexpr float kThick = kHalves ? 0.5f : 1.f;
    const Layer (*paper_layer)[3] = kHalves ? po_.half_layer : po_.layer;
    auto blend = [](const float* v, int k, int sub, int stride) {
      if (!kHalves) return 0.125f * v[stride * (k - 1)] + 0.75f * v[stride * k] + 0.125f * v[stride * (k + 1)];
      return 0.75f * v[stride * k] + 0.25f * v[stride * (k + (sub == 0 ? 1 : -1))];
    };
    for (int k = layers; k >= 1; --k) {  // shifted index: voxel k - 1
      for (int sub = 0; sub < kSubs; ++sub) {
        const int b = PaperOptics::bin(blend(occ_.data(), k, sub, 1));
        bool mixed = false;
        if constexpr (kPigment) {
          float pk[3], ps[3];
          for (int ch = 0; ch < 3; ++ch) {
            pk[ch] = blend(k_.data() + ch, k, sub, 3), ps[ch] = blend(s_.data() + ch, k, sub, 3);
            mixed = mixed || pk[ch] > 0.f || ps[ch] > 0.f;
          }
          if (mixed) {
            Layer l[3];
            for (int ch = 0; ch < 3; ++ch)  // a channel already hidden needs no layer below it
              l[ch] = t[ch] < kOpaque ? Layer{0.f, 0.f}
                                      : km_layer(kThick * (po_.k[ch][b] + pk[ch]), kThick * (po_.s[b] + ps[ch]));
            add_below(l);
          }
        }
        if (!mixed && b > 0) add_below(paper_layer[b]);
      }
      if (t[0] < kOpaque && t[1] < kOpaque && t[2] < kOpaque) break;  // nothing below shows
    }
    out[0] = r[0], out[1] = r[1], out[2] = r[2];
  }

  /// The paper occupancy of sheet column line x = ci (every j, z fastest),
  /// unpacked once for the three lines a column's neighbourhood reads: each
  /// voxel is read by up to nine taps, and the lines come in order.
  const float* paper_occupancy(int ci) {
    const std::size_t slot = std::size_t(ci % 3);
    std::vector<float>& line = lines_[slot];
    if (line_x_[slot] != ci) {
      line.resize(std::size_t(c_.size_y()) * depth_);
      const std::size_t first = c_.paper_index(ci, 0, 0);
      for (std::size_t n = 0; n < line.size(); ++n) line[n] = c_.paper_occupancy(first + n);
      line_x_[slot] = ci;
    }
    return line.data();
  }

  const Canvas& c_;
  const PaperOptics& po_;
  const int depth_;
  std::vector<float> occ_, k_, s_;
  std::vector<float> lines_[3];
  int line_x_[3] = {-1, -1, -1};
};

}  // namespace

PreviewImage render_preview(const Canvas& c, const PreviewOptions& o) {
  const PaperLook* look = find_paper_look(o.paper);
  if (!look) throw InputError(fmt::format("--paper: unknown paper look '{}' (known: {})", o.paper,
                                          fmt::join(paper_look_names(), ", ")));
  if (!(o.light_elevation_deg > 0.f && o.light_elevation_deg <= 90.f))
    throw InputError(fmt::format("--light-elevation: must be in (0, 90], got {}", o.light_elevation_deg));
  if (!std::isfinite(o.light_azimuth_deg)) throw InputError("--light-azimuth: must be finite");
  if (o.width < 0 || o.height < 0 || o.width > 32768 || o.height > 32768)
    throw InputError(fmt::format("--size: must be within 32768 x 32768, got {} x {}", o.width, o.height));
  const int nx = c.size_x(), ny = c.size_y();
  const int width = o.width > 0 ? o.width : nx, height = o.height > 0 ? o.height : ny;

  // The sun: direction as in the add-on's framing.sun_direction.
  const float elevation = o.light_elevation_deg * kPi / 180.f, azimuth = o.light_azimuth_deg * kPi / 180.f;
  // tan(90 degrees) in float is huge or negative: a sun that high casts no
  // shadow over the canvas's height anyway.
  const float sin_el = std::sin(elevation), tan_el = std::tan(std::min(elevation, 89.9f * kPi / 180.f));
  const float dx = std::cos(azimuth), dy = std::sin(azimuth);
  // Exposure: a lit column shows its reflectance (a calibrated scan).
  const float exposure = 1.f / (sin_el + PreviewLight::kAmbient);
  const float lit = 1.f, shaded = PreviewLight::kShadowLight;  // share of the sun

  const PaperOptics optics(*look, c.solid_threshold());
  const std::uint16_t* h = c.height_data();
  const float tallest = nx && ny ? *std::max_element(h, h + std::size_t(nx) * ny) : 0.f;
  const int reach = std::min(64, static_cast<int>(std::ceil(c.size_z() / std::max(tan_el, 1e-3f))));

  // Relief shadows: a column whose top lies below the line to the sun over
  // the columns toward it gets only part of the sun. Step n toward the sun
  // lands on column (i, j) + (di, dj)[n] (the offsets do not depend on i, j)
  // and shades when its height exceeds own + rise[n], i.e. (heights are
  // integers) when height - own > floor(rise[n]). A column of height `own`
  // needs only the steps whose line stays below the tallest column.
  struct Step {
    int di, dj, rise;
  };
  std::vector<Step> steps;
  for (int step = 1; step <= reach; ++step)
    steps.push_back({static_cast<int>(std::floor(0.5f + dx * step)), static_cast<int>(std::floor(0.5f + dy * step)),
                     static_cast<int>(std::floor(step * tan_el))});
  std::vector<int> steps_for(std::size_t(tallest) + 1, 0);
  for (int own = 0; own <= int(tallest); ++own)
    for (int step = 1; step <= reach && own + step * tan_el < tallest; ++step) steps_for[own] = step;
  // Relief shading: the sun on the height field's slope (central differences
  // dx, dy of whole voxels, clamped to +-kMaxSlope), Lambert relative to a
  // flat column, the slope softened by kRelief; a table over (dx, dy).
  constexpr int kMaxSlope = 8;
  constexpr float kRelief = 0.5f;
  const float sun[3] = {std::cos(elevation) * dx, std::cos(elevation) * dy, sin_el};
  float slope_light[2 * kMaxSlope + 1][2 * kMaxSlope + 1];
  for (int a = -kMaxSlope; a <= kMaxSlope; ++a)
    for (int b = -kMaxSlope; b <= kMaxSlope; ++b) {
      const float nx_ = -kRelief * 0.5f * a, ny_ = -kRelief * 0.5f * b;
      const float n_dot_l = (nx_ * sun[0] + ny_ * sun[1] + sun[2]) / std::sqrt(nx_ * nx_ + ny_ * ny_ + 1.f);
      slope_light[a + kMaxSlope][b + kMaxSlope] = std::max(0.f, n_dot_l) / sin_el;
    }
  auto slope_at = [&](int i, int j) {
    const std::size_t at = std::size_t(j) * nx + i;
    const int hx0 = h[i > 0 ? at - 1 : at], hx1 = h[i + 1 < nx ? at + 1 : at];
    const int hy0 = h[j > 0 ? at - nx : at], hy1 = h[j + 1 < ny ? at + nx : at];
    const int a = std::clamp(hx1 - hx0, -kMaxSlope, kMaxSlope), b = std::clamp(hy1 - hy0, -kMaxSlope, kMaxSlope);
    return slope_light[a + kMaxSlope][b + kMaxSlope];
  };

  // Columns at least `margin` from every edge need no bounds checks.
  int margin = 0;
  for (const Step& s : steps) margin = std::max({margin, std::abs(s.di), std::abs(s.dj)});
  auto light_at = [&](int i, int j) {
    const std::size_t at = std::size_t(j) * nx + i;
    const int own = h[at];
    const int n = steps_for[own];
    if (i >= margin && j >= margin && i < nx - margin && j < ny - margin) {
      for (int s = 0; s < n; ++s)
        if (int(h[at + std::ptrdiff_t(steps[s].dj) * nx + steps[s].di]) - own > steps[s].rise) return shaded;
      return lit;
    }
    for (int s = 0; s < n; ++s) {
      const int si = i + steps[s].di, sj = j + steps[s].dj;
      if (si < 0 || sj < 0 || si >= nx || sj >= ny) break;
      if (int(h[std::size_t(sj) * nx + si]) - own > steps[s].rise) return shaded;
    }
    return lit;
  };

  PreviewImage img;
  img.width = width;
  img.height = height;
  img.rgb.assign(std::size_t(width) * height * 3, 0.f);
  // One task per run of image columns: their sheet columns [i0, i1) x all j
  // are computed into a strip (paper is stored x-major, z fastest: the strip
  // walks memory in order), then box-filtered into the image.
  tbb::parallel_for(tbb::blocked_range<int>(0, width, 4), [&](const tbb::blocked_range<int>& cols) {
    std::vector<float> strip;
    Reconstruction columns(c, optics);
    const bool fine = width >= nx && height >= ny;  // a pixel per column or more
    for (int px = cols.begin(); px < cols.end(); ++px) {
      const int i0 = static_cast<int>(std::floor(double(px) * nx / width));
      const int i1 = std::min(nx, std::max(i0 + 1, static_cast<int>(std::floor(double(px + 1) * nx / width))));
      const int wi = i1 - i0;
      strip.resize(std::size_t(wi) * ny * 3);
      for (int i = i0; i < i1; ++i)
        for (int j = 0; j < ny; ++j) {
          float* out = strip.data() + (std::size_t(j) * wi + (i - i0)) * 3;
          columns.reflectance(i, j, fine, out);
          const float light = (sin_el * light_at(i, j) * slope_at(i, j) + PreviewLight::kAmbient) * exposure;
          out[0] *= light, out[1] *= light, out[2] *= light;
        }
      // Box filter; scanline 0 is the far edge (y = max).
      for (int row = 0; row < height; ++row) {
        const int py = height - 1 - row;
        const int j0 = static_cast<int>(std::floor(double(py) * ny / height));
        const int j1 = std::min(ny, std::max(j0 + 1, static_cast<int>(std::floor(double(py + 1) * ny / height))));
        float sum[3] = {0.f, 0.f, 0.f};
        for (int j = j0; j < j1; ++j)
          for (int i = 0; i < wi; ++i) {
            const float* v = strip.data() + (std::size_t(j) * wi + i) * 3;
            sum[0] += v[0], sum[1] += v[1], sum[2] += v[2];
          }
        const float inv = 1.f / float((j1 - j0) * wi);
        float* dst = img.rgb.data() + (std::size_t(row) * width + px) * 3;
        dst[0] = sum[0] * inv, dst[1] = sum[1] * inv, dst[2] = sum[2] * inv;
      }
    }
  });
  return img;
}

}  // namespace pencilvox
