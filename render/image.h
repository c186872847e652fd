// An RGBA8 image, rows top to bottom, and PNG output.
#pragma once

#include <cstdint>
#include <memory>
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

// Writes RGB PNGs (alpha dropped: frames are opaque). Keeps its buffers and zlib's state from one
// image to the next: fresh memory for each frame costs about as much in page faults as the
// encoding. Throws std::runtime_error on failure. Used by one thread at a time.
class PngWriter {
 public:
  PngWriter();
  ~PngWriter();
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;
  void write(const std::string& path, const Image& image);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One image: a PngWriter of its own.
void write_png(const std::string& path, const Image& image);

}  // namespace slosh::render
