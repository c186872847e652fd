// Perceptually uniform colour maps (viridis, inferno) and the scalar -> colour mapping that frames
// and colour bars share.
#pragma once

namespace slosh::render {

struct Rgb {
  float r = 0, g = 0, b = 0;  // sRGB, 0..1
};

enum class ColorMap { Viridis, Inferno };

// t is clamped to [0, 1].
Rgb sample(ColorMap map, double t);

// Maps value in [lo, hi] (clamped) to the colour map.
inline Rgb map_value(ColorMap map, double value, double lo, double hi) {
  const double span = hi - lo;
  return sample(map, span > 0 ? (value - lo) / span : 0.0);
}

}  // namespace slosh::render
