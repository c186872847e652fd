// An RGBA8 image, rows top to bottom, and PNG output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace slosh::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top

  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
};

// Writes an RGB PNG (alpha dropped: frames are opaque). Throws std::runtime_error on failure.
void write_png(const std::string& path, const Image& image);

}  // namespace slosh::render
