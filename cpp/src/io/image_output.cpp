#include "io/image_output.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

namespace furrow {
namespace {

std::string extensionOf(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e;
}

float linearToSrgb(float c) {
  if (!(c > 0.0f)) return 0.0f;  // also maps NaN to black in the preview
  c = std::min(c, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

void writeWith(const std::string& path, const OIIO::ImageSpec& spec, const void* data) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error(path + ": " + OIIO::geterror());
  if (!out->open(path, spec) || !out->write_image(spec.format, data) || !out->close()) {
    const std::string err = out->geterror();
    std::remove(path.c_str());
    throw std::runtime_error(path + ": " + err);
  }
}

}  // namespace

void writeImage(const std::string& path, const float* rgba, int width, int height) {
  const std::string ext = extensionOf(path);
  if (ext != ".exr" && ext != ".png")
    throw std::runtime_error(path + ": unsupported image format (use .exr or .png)");
  if (ext == ".exr") {
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");
    writeWith(path, spec, rgba);
  } else {
    std::vector<unsigned char> rgb(size_t(width) * size_t(height) * 3);
    for (size_t i = 0; i < size_t(width) * size_t(height); ++i)
      for (int c = 0; c < 3; ++c)
        rgb[i * 3 + size_t(c)] =
            (unsigned char)std::lround(255.0f * linearToSrgb(rgba[i * 4 + size_t(c)]));
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    writeWith(path, spec, rgb.data());
  }
}

}  // namespace furrow
