// SPDX-License-Identifier: GPL-3.0-or-later
/// @file image_file.h
/// @brief Images through OpenImageIO: data images (EXR) and previews (PNG).
#pragma once

#include <string>
#include <vector>

namespace pencilvox {

/// A float image, row-major, channels interleaved; scanline 0 first.
struct FloatImage {
  int width = 0, height = 0, channels = 1;
  std::vector<float> pixels;
};

/// Writes atomically; the format comes from the extension (.exr keeps floats,
/// .png is 8-bit with values clamped to [0, 1]). InputError on an extension
/// OIIO cannot write.
void write_image(const FloatImage& image, const std::string& path);

/// Reads any image OIIO reads, as floats.
FloatImage read_image(const std::string& path);

}  // namespace pencilvox
