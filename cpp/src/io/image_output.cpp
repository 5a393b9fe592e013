#include "io/image_output.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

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

// Temporary sibling that keeps the extension, so OIIO picks the same format.
std::string temporaryName(const std::string& path, const std::string& ext) {
  return path.substr(0, path.size() - ext.size()) + ".tmp" + std::to_string(::getpid()) + ext;
}

float linearToSrgb(float c) {
  if (!(c > 0.0f)) return 0.0f;  // also maps NaN to black in the preview
  c = std::min(c, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

void writeWith(const std::string& tmp, const OIIO::ImageSpec& spec, const void* data) {
  auto out = OIIO::ImageOutput::create(tmp);
  if (!out) throw std::runtime_error(tmp + ": " + OIIO::geterror());
  if (!out->open(tmp, spec) || !out->write_image(spec.format, data) || !out->close()) {
    const std::string err = out->geterror();
    std::remove(tmp.c_str());
    throw std::runtime_error(tmp + ": " + err);
  }
}

}  // namespace

void writeImage(const std::string& path, const float* rgba, int width, int height) {
  const std::string ext = extensionOf(path);
  if (ext.empty()) throw std::runtime_error(path + ": no file extension to choose a format");
  const std::string tmp = temporaryName(path, ext);
  if (ext == ".exr") {
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");
    writeWith(tmp, spec, rgba);
  } else {
    std::vector<unsigned char> rgb(size_t(width) * size_t(height) * 3);
    for (size_t i = 0; i < size_t(width) * size_t(height); ++i)
      for (int c = 0; c < 3; ++c)
        rgb[i * 3 + size_t(c)] =
            (unsigned char)std::lround(255.0f * linearToSrgb(rgba[i * 4 + size_t(c)]));
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    writeWith(tmp, spec, rgb.data());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the finished image into place");
  }
}

}  // namespace furrow
