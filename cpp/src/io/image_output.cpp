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

const std::vector<std::string>& exrCompressions() {
  static const std::vector<std::string> kNames = {"none",  "rle", "zips", "zip",  "piz",
                                                  "pxr24", "b44", "b44a", "dwaa", "dwab"};
  return kNames;
}

bool isExrCompression(const std::string& name) {
  const auto& names = exrCompressions();
  return std::find(names.begin(), names.end(), name) != names.end();
}

void writeImage(const std::string& path, const float* rgba, int width, int height) {
  const std::string ext = extensionOf(path);
  if (ext != ".exr" && ext != ".png")
    throw std::runtime_error(path + ": unsupported image format (use .exr or .png)");
  if (ext == ".exr") {
    ExrImage img;
    img.width = img.fullWidth = width;
    img.height = img.fullHeight = height;
    img.channels = {"R", "G", "B", "A"};
    img.pixels.assign(rgba, rgba + size_t(width) * size_t(height) * 4);
    writeExr(path, img);
    return;
  }
  std::vector<unsigned char> rgb(size_t(width) * size_t(height) * 3);
  for (size_t i = 0; i < size_t(width) * size_t(height); ++i)
    for (int c = 0; c < 3; ++c)
      rgb[i * 3 + size_t(c)] =
          (unsigned char)std::lround(255.0f * linearToSrgb(rgba[i * 4 + size_t(c)]));
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  writeWith(path, spec, rgb.data());
}

void writeExr(const std::string& path, const ExrImage& image) {
  if (extensionOf(path) != ".exr")
    throw std::runtime_error(path + ": multi-channel outputs are OpenEXR (.exr)");
  const int nc = int(image.channels.size());
  if (nc == 0 || image.pixels.size() != size_t(image.width) * size_t(image.height) * size_t(nc))
    throw std::runtime_error(path + ": pixel data does not match the channels");
  if (!isExrCompression(image.compression))
    throw std::invalid_argument(path + ": unknown OpenEXR compression '" + image.compression +
                                "'");
  OIIO::ImageSpec spec(image.width, image.height, nc, OIIO::TypeDesc::FLOAT);
  if (!image.halfChannels.empty()) {  // per-channel storage; the data stays float
    for (const std::string& name : image.channels) {
      const bool half = std::find(image.halfChannels.begin(), image.halfChannels.end(),
                                  name) != image.halfChannels.end();
      spec.channelformats.push_back(half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    }
  }
  spec.x = image.x;
  spec.y = image.y;
  spec.full_x = spec.full_y = 0;
  spec.full_width = image.fullWidth;
  spec.full_height = image.fullHeight;
  spec.channelnames = image.channels;
  spec.alpha_channel = -1;
  for (int c = 0; c < nc; ++c)
    if (image.channels[size_t(c)] == "A") spec.alpha_channel = c;
  spec.attribute("compression", image.compression);
  for (const ExrAttribute& a : image.attributes) switch (a.kind) {
      case ExrAttribute::Kind::String: spec.attribute(a.name, a.text); break;
      case ExrAttribute::Kind::Float: spec.attribute(a.name, float(a.number)); break;
      case ExrAttribute::Kind::Int: spec.attribute(a.name, int(a.number)); break;
      case ExrAttribute::Kind::Matrix:
        spec.attribute(a.name, OIIO::TypeDesc::TypeMatrix44, a.matrix);
        break;
    }
  writeWith(path, spec, image.pixels.data());
}

std::string imageHeaderError(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    const std::string why = OIIO::geterror();
    return why.empty() ? "cannot be read as an image" : why;
  }
  const OIIO::ImageSpec& spec = in->spec();
  in->close();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) return "has no pixels";
  return {};
}

ExrImage readExr(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error(path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ExrImage img;
  img.width = spec.width;
  img.height = spec.height;
  img.x = spec.x;
  img.y = spec.y;
  img.fullWidth = spec.full_width;
  img.fullHeight = spec.full_height;
  img.channels = spec.channelnames;
  img.pixels.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
    throw std::runtime_error(path + ": " + in->geterror());
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    ExrAttribute a;
    a.name = p.name().string();
    if (p.type() == OIIO::TypeDesc::TypeMatrix44) {
      a.kind = ExrAttribute::Kind::Matrix;
      std::copy_n(static_cast<const float*>(p.data()), 16, a.matrix);
    } else if (p.type() == OIIO::TypeDesc::TypeFloat) {
      a.kind = ExrAttribute::Kind::Float;
      a.number = p.get_float();
    } else if (p.type() == OIIO::TypeDesc::TypeInt) {
      a.kind = ExrAttribute::Kind::Int;
      a.number = p.get_int();
    } else {
      a.text = p.get_string(1 << 20);
    }
    img.attributes.push_back(a);
  }
  in->close();
  return img;
}

}  // namespace furrow
