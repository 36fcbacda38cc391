// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/optics.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace pencilvox {

const std::vector<NamedPigment>& named_pigments() {
  static const std::vector<NamedPigment> table = {
      {"quinacridone_rose", {{0.22f, 1.47f, 0.57f}, {0.05f, 0.003f, 0.03f}}},
      {"indian_red", {{0.46f, 1.07f, 1.50f}, {1.28f, 0.38f, 0.21f}}},
      {"cadmium_yellow", {{0.10f, 0.36f, 3.45f}, {0.97f, 0.65f, 0.007f}}},
      {"hookers_green", {{1.62f, 0.61f, 1.64f}, {0.01f, 0.012f, 0.003f}}},
      {"cerulean_blue", {{1.52f, 0.32f, 0.25f}, {0.06f, 0.26f, 0.40f}}},
      {"burnt_umber", {{0.74f, 1.54f, 2.10f}, {0.09f, 0.09f, 0.004f}}},
      {"cadmium_red", {{0.14f, 1.08f, 1.68f}, {0.77f, 0.015f, 0.018f}}},
      {"brilliant_orange", {{0.13f, 0.81f, 3.45f}, {0.005f, 0.009f, 0.007f}}},
      {"hansa_yellow", {{0.06f, 0.21f, 1.78f}, {0.50f, 0.88f, 0.009f}}},
      {"phthalo_green", {{1.55f, 0.47f, 0.63f}, {0.01f, 0.05f, 0.035f}}},
      {"french_ultramarine", {{0.86f, 0.86f, 0.06f}, {0.005f, 0.005f, 0.09f}}},
      {"interference_lilac", {{0.08f, 0.11f, 0.07f}, {1.25f, 0.42f, 1.43f}}},
  };
  return table;
}

const NamedPigment* find_named_pigment(const std::string& name) {
  for (const auto& p : named_pigments())
    if (p.name == name) return &p;
  return nullptr;
}

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

KubelkaMunk km_from_srgb(float r, float g, float b) {
  auto k_of = [](float c) {
    const float R = std::clamp(srgb_to_linear(c), 0.001f, 0.999f);
    return (1.f - R) * (1.f - R) / (2.f * R);
  };
  return {{kSrgbScattering * k_of(r), kSrgbScattering * k_of(g), kSrgbScattering * k_of(b)},
          {kSrgbScattering, kSrgbScattering, kSrgbScattering}};
}

bool parse_hex_color(const std::string& text, float rgb[3]) {
  if (text.size() != 7 || text[0] != '#') return false;
  for (std::size_t i = 1; i < 7; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(text[i]))) return false;
  for (int c = 0; c < 3; ++c) rgb[c] = std::stoi(text.substr(1 + 2 * c, 2), nullptr, 16) / 255.f;
  return true;
}

}  // namespace pencilvox
