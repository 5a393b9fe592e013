// Image files through OpenImageIO. Written to exactly the given path (a
// failed write removes it): the Python side (furrow.outputs) writes every
// output of a command to a hidden temporary and publishes them together.
#pragma once
#include <string>

namespace furrow {

// rgba: linear float, 4 channels, row-major from the top-left pixel.
// .exr -> 32-bit float RGBA; .png -> sRGB 8-bit RGB; anything else is refused.
// Throws std::runtime_error with the path and OIIO's message on failure.
void writeImage(const std::string& path, const float* rgba, int width, int height);

}  // namespace furrow
