// SPDX-License-Identifier: GPL-3.0-or-later
/// @file optics.h
/// @brief Kubelka-Munk coefficients of pencils (ARCHITECTURE section 5).
#pragma once

#include <string>
#include <vector>

#include "core/canvas.h"

namespace pencilvox {

/// K and S per unit pigment amount.
struct KubelkaMunk {
  Rgb k, s;
};

struct NamedPigment {
  std::string name;
  KubelkaMunk km;
};

/// The pigments of Curtis et al. 1997, figure 5.
const std::vector<NamedPigment>& named_pigments();
/// Nullptr when the name is unknown.
const NamedPigment* find_named_pigment(const std::string& name);

/// sRGB (0..1, gamma encoded) to linear reflectance.
float srgb_to_linear(float c);
/// Scattering per unit amount given to pencils defined by an sRGB colour:
/// only K / S follows from the colour; this sets how thick a layer must be
/// to hide the paper. A light stroke lays about 0.1 to 0.3 of pigment per
/// voxel; at 16 that hides the paper in every channel, so a light touch is a
/// paler tint of the same hue through the paper it leaves bare, as with a
/// real pencil's opaque, waxy pigment. At 4 a thin layer let the paper
/// through in the channels the colour hardly absorbs: light blue turned sky
/// blue, light yellow lemon (hue 19 and 17 degrees off the burnished swatch
/// in Cycles). The named pigments of Curtis et al. are watercolour films and
/// hide far less.
inline constexpr float kSrgbScattering = 16.f;

/// Inverts an sRGB colour on linear reflectance: S = kSrgbScattering per
/// channel and K = S (1 - R)^2 / (2 R), R clamped to [0.001, 0.999] so K
/// stays finite.
KubelkaMunk km_from_srgb(float r, float g, float b);
/// Parses "#rrggbb"; false when malformed.
bool parse_hex_color(const std::string& text, float rgb[3]);

}  // namespace pencilvox
