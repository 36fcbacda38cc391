// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/optics.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/generated/pigments_json.h"

namespace pencilvox {

namespace {
// data/pigments.json, shared with the add-on (core/drawing_doc.py).
std::vector<NamedPigment> parse_pigments() {
  const auto j = nlohmann::json::parse(k_pigments_json);
  if (j.value("format", "") != "pencilvox.pigments/1") throw std::logic_error("data/pigments.json: unknown format");
  std::vector<NamedPigment> out;
  for (const auto& p : j.at("pigments")) {
    NamedPigment named;
    named.name = p.at("name").get<std::string>();
    auto rgb = [&](const char* key) {
      const auto& v = p.at(key);
      if (!v.is_array() || v.size() != 3) throw std::logic_error("data/pigments.json: " + named.name + "." + key);
      return Rgb{v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
    };
    named.km = {rgb("k"), rgb("s")};
    out.push_back(named);
  }
  return out;
}
}  // namespace

const std::vector<NamedPigment>& named_pigments() {
  static const std::vector<NamedPigment> table = parse_pigments();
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
