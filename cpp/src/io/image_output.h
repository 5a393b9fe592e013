// Image files through OpenImageIO. Written to exactly the given path (a
// failed write removes it): the Python side (furrow.outputs) writes every
// output of a command to a hidden temporary and publishes them together.
#pragma once
#include <string>
#include <vector>

namespace furrow {

// rgba: linear float, 4 channels, row-major from the top-left pixel.
// .exr -> 32-bit float RGBA; .png -> sRGB 8-bit RGB; anything else is refused.
// Throws std::runtime_error with the path and OIIO's message on failure.
void writeImage(const std::string& path, const float* rgba, int width, int height);

// A header attribute of a multi-channel EXR (render metadata).
struct ExrAttribute {
  enum class Kind { String, Float, Int, Matrix } kind = Kind::String;
  std::string name;
  std::string text;
  double number = 0;
  float matrix[16] = {};  // row-major, USD's row-vector convention
};

// OpenEXR's compressions by OpenImageIO's names (the values of a
// RenderProduct's driver:parameters:OpenEXR:compression, as husk reads it).
// The lossless ones: none rle zips zip piz b44 (b44/b44a are lossy on half
// channels only); pxr24 rounds float to 24 bits; dwaa/dwab are lossy.
const std::vector<std::string>& exrCompressions();
bool isExrCompression(const std::string& name);

// A multi-channel EXR (a render product): `pixels` interleaves `channels`
// per pixel over the data window (width x height at (x, y)) inside the
// display window (fullWidth x fullHeight at 0, 0). Channels listed in
// `halfChannels` are stored as 16-bit half (a RenderVar of dataType half or
// color3h), the others as 32-bit float.
struct ExrImage {
  int width = 0, height = 0, x = 0, y = 0, fullWidth = 0, fullHeight = 0;
  std::vector<std::string> channels;
  std::vector<std::string> halfChannels;
  std::vector<float> pixels;
  std::vector<ExrAttribute> attributes;
  std::string compression = "zip";  // OpenEXR's own default
};

// Written to exactly this path as writeImage (furrow.outputs publishes it).
// Throws std::invalid_argument (Python's ValueError) for an unknown
// compression, before anything is written.
void writeExr(const std::string& path, const ExrImage& image);

// Reads every channel of an EXR as float (also: the check that a file is
// complete - a truncated file fails to read). Attributes come back as
// strings, numbers or matrices. Throws std::runtime_error on failure.
ExrImage readExr(const std::string& path);

// Why OpenImageIO cannot read the image's header (empty when it can): a
// texture that is not an image, empty or a folder gets a warning and its
// fallback instead of silently black lookups.
std::string imageHeaderError(const std::string& path);

}  // namespace furrow
