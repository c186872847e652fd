// PNG output through stb_image_write (the one translation unit with its implementation).
#include "image.h"

#include <stdexcept>

#include <zlib.h>

#include <cstdlib>

namespace {

// zlib's deflate instead of stb's own: PNG encoding is about half of a frame's cost. Level 2 makes
// files within 2 % of level 6 on our frames (312 vs 307 kB, stb's own: 359 kB) in less time.
// Returns malloc'd memory, which stb frees.
unsigned char* zlib_compress(unsigned char* data, int len, int* out_len, int /*quality*/) {
  uLongf size = compressBound(static_cast<uLong>(len));
  auto* out = static_cast<unsigned char*>(std::malloc(size));
  if (!out) return nullptr;
  if (compress2(out, &size, data, static_cast<uLong>(len), 2) != Z_OK) {
    std::free(out);
    return nullptr;
  }
  *out_len = static_cast<int>(size);
  return out;
}

}  // namespace

#define STBIW_ZLIB_COMPRESS zlib_compress
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO_FILE_NAMES_WIDE
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace slosh::render {

void write_png(const std::string& path, const Image& image) {
  // RGB keeps the files a quarter smaller than RGBA, and ffmpeg needs no alpha
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
  for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) {
    rgb[3 * i] = image.rgba[4 * i];
    rgb[3 * i + 1] = image.rgba[4 * i + 1];
    rgb[3 * i + 2] = image.rgba[4 * i + 2];
  }
  if (!stbi_write_png(path.c_str(), image.width, image.height, 3, rgb.data(), image.width * 3))
    throw std::runtime_error("cannot write PNG " + path);
}

}  // namespace slosh::render
