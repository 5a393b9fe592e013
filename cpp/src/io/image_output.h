// Image files through OpenImageIO, written atomically: to a temporary name
// in the target's folder, renamed over the target only once complete.
#pragma once
#include <string>

namespace furrow {

// rgba: linear float, 4 channels, row-major from the top-left pixel.
// .exr -> 32-bit float RGBA; any 8-bit format (.png, .jpg, ...) -> sRGB RGB.
// Throws std::runtime_error with the path and OIIO's message on failure.
void writeImage(const std::string& path, const float* rgba, int width, int height);

}  // namespace furrow
