// Reads the structure of a GIF file (GIF89a, W3C/CompuServe 1990): the logical screen size, the
// images it holds and their delays, without decoding pixels. For the tests of video.gif.
#pragma once

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace gif_test {

struct GifInfo {
  bool valid = false;
  int width = 0, height = 0;   // logical screen, pixels
  int frames = 0;              // image descriptors
  std::vector<int> delays_cs;  // per graphic control extension, centiseconds
  bool loops = false;          // NETSCAPE2.0 application extension present
};

inline GifInfo read_gif_info(const std::string& path) {
  GifInfo g;
  std::ifstream in(path, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto u8 = [&](std::size_t i) { return i < b.size() ? static_cast<std::uint8_t>(b[i]) : 0; };
  const auto u16 = [&](std::size_t i) { return u8(i) | (u8(i + 1) << 8); };
  if (b.size() < 13 || b.compare(0, 3, "GIF") != 0) return g;
  g.width = u16(6);
  g.height = u16(8);
  std::size_t at = 13;
  if (u8(10) & 0x80) at += 3u * (1u << ((u8(10) & 7) + 1));
  const auto skip_sub_blocks = [&]() {
    while (at < b.size() && u8(at) != 0) at += 1 + u8(at);
    ++at;
  };
  while (at < b.size()) {
    const std::uint8_t tag = u8(at);
    if (tag == 0x3B) {  // trailer
      g.valid = true;
      break;
    }
    if (tag == 0x21) {  // extension
      const std::uint8_t label = u8(at + 1);
      if (label == 0xF9) g.delays_cs.push_back(u16(at + 4));
      if (label == 0xFF && b.compare(at + 3, 11, "NETSCAPE2.0") == 0) g.loops = true;
      at += 2;
      skip_sub_blocks();
    } else if (tag == 0x2C) {  // image descriptor
      ++g.frames;
      const std::uint8_t packed = u8(at + 9);
      at += 10;
      if (packed & 0x80) at += 3u * (1u << ((packed & 7) + 1));
      ++at;  // LZW minimum code size
      skip_sub_blocks();
    } else {
      break;  // not a GIF block: invalid
    }
  }
  return g;
}

}  // namespace gif_test
