// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/error.h"
#include "io/image_file.h"

using namespace pencilvox;

TEST(ImageFile, ExrKeepsFloatsAndScanlineOrder) {
  FloatImage img{3, 2, 1, {0.f, 0.5f, 1.f, 2.f, 3.25f, -1.f}};
  const std::string path = (std::filesystem::temp_directory_path() / ("pv-img-" + std::to_string(::getpid()) + ".exr")).string();
  write_image(img, path);
  const FloatImage back = read_image(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.channels, 1);
  EXPECT_EQ(back.pixels, img.pixels);
}

TEST(ImageFile, PngIsEightBit) {
  FloatImage img{2, 1, 3, {1.f, 0.f, 0.f, 0.f, 0.5f, 1.f}};
  const std::string path = (std::filesystem::temp_directory_path() / ("pv-img-" + std::to_string(::getpid()) + ".png")).string();
  write_image(img, path);
  const FloatImage back = read_image(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.pixels.size(), 6u);
  EXPECT_FLOAT_EQ(back.pixels[0], 1.f);
  EXPECT_NEAR(back.pixels[4], 0.5f, 1.f / 255);
}

TEST(ImageFile, UnknownExtensionIsAnInputError) {
  FloatImage img{1, 1, 1, {0.f}};
  EXPECT_THROW(write_image(img, "/tmp/x.notanimage"), InputError);
}
