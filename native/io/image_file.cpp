// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/image_file.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "core/error.h"
#include "io/atomic_output.h"

namespace pencilvox {

void write_image(const FloatImage& image, const std::string& path) {
  if (image.width < 1 || image.height < 1 || image.channels < 1 ||
      image.pixels.size() != std::size_t(image.width) * image.height * image.channels)
    throw std::logic_error("write_image: pixel buffer does not match the image size");
  const std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  write_atomically(path, [&](const std::string& temporary) {
    // The temporary name hides the extension from OIIO; name the format.
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw InputError(fmt::format("{}: cannot write images of type '{}'", path, ext));
    const bool floats = out->supports("channelformat:float") || ext == ".exr" || ext == ".tif" || ext == ".tiff";
    OIIO::ImageSpec spec(image.width, image.height, image.channels, floats ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (ext == ".exr") spec.attribute("compression", "zip");
    if (!out->open(temporary, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()) || !out->close())
      throw InputError(fmt::format("{}: cannot write: {}", path, out->geterror()));
  });
}

FloatImage read_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(fmt::format("{}: cannot read image: {}", path, OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  FloatImage image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw InputError(fmt::format("{}: cannot read image: {}", path, in->geterror()));
  in->close();
  return image;
}

}  // namespace pencilvox
