// Colour maps and the scalar -> colour mapping that frames and colour bars share: viridis and
// inferno (perceptually uniform, dark at the low end) and ColorBrewer's YlOrRd (light yellow to
// dark red, never black: the baffle's stress stays readable where it is small).
#pragma once

namespace slosh::render {

struct Rgb {
  float r = 0, g = 0, b = 0;  // sRGB, 0..1
};

enum class ColorMap { Viridis, Inferno, YlOrRd };

// t is clamped to [0, 1].
Rgb sample(ColorMap map, double t);

// Maps value in [lo, hi] (clamped) to the colour map.
inline Rgb map_value(ColorMap map, double value, double lo, double hi) {
  const double span = hi - lo;
  return sample(map, span > 0 ? (value - lo) / span : 0.0);
}

}  // namespace slosh::render
