// Colour-map tables: 17 anchors (every 16th entry of the published 256-entry tables of
// van der Walt & Smith, matplotlib 1.5 / BIDS colormap, CC0), linearly interpolated. With anchors
// this close the interpolation stays within about 1/255 of the full tables.
#include "colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace slosh::render {
namespace {

using Table = std::array<Rgb, 17>;  // entries 0, 16, ..., 240, 255 of the 256-entry tables

constexpr Table kViridis = {{
    {0.267004f, 0.004874f, 0.329415f}, {0.282327f, 0.094955f, 0.417331f},
    {0.278826f, 0.175490f, 0.483397f}, {0.258965f, 0.251537f, 0.524736f},
    {0.229739f, 0.322361f, 0.545706f}, {0.199430f, 0.387607f, 0.554642f},
    {0.172719f, 0.448791f, 0.557885f}, {0.149039f, 0.508051f, 0.557250f},
    {0.127568f, 0.566949f, 0.550556f}, {0.120638f, 0.625828f, 0.533488f},
    {0.157851f, 0.683765f, 0.501686f}, {0.246070f, 0.738910f, 0.452024f},
    {0.369214f, 0.788888f, 0.382914f}, {0.515992f, 0.831158f, 0.294279f},
    {0.678489f, 0.863742f, 0.189503f}, {0.845561f, 0.887322f, 0.099702f},
    {0.993248f, 0.906157f, 0.143936f},
}};

constexpr Table kInferno = {{
    {0.001462f, 0.000466f, 0.013866f}, {0.042253f, 0.028139f, 0.141141f},
    {0.129285f, 0.047293f, 0.290788f}, {0.238273f, 0.036621f, 0.396353f},
    {0.341500f, 0.062325f, 0.429425f}, {0.441207f, 0.099338f, 0.431594f},
    {0.540920f, 0.134729f, 0.415123f}, {0.640135f, 0.171438f, 0.381065f},
    {0.735683f, 0.215906f, 0.330245f}, {0.822386f, 0.275197f, 0.266085f},
    {0.894305f, 0.353399f, 0.193584f}, {0.946965f, 0.449191f, 0.115272f},
    {0.978422f, 0.557937f, 0.034931f}, {0.987874f, 0.675267f, 0.065257f},
    {0.974638f, 0.797692f, 0.206332f}, {0.947594f, 0.917399f, 0.410665f},
    {0.988362f, 0.998364f, 0.644924f},
}};

// Position of anchor k in the 256-entry table, as a fraction of 255.
double anchor_position(std::size_t k) { return k == 16 ? 1.0 : (16.0 * k) / 255.0; }

}  // namespace

Rgb sample(ColorMap map, double t) {
  const Table& table = map == ColorMap::Viridis ? kViridis : kInferno;
  if (!(t > 0)) return table.front();  // also catches NaN
  if (t >= 1) return table.back();
  // entry k sits at k/255 in matplotlib's lookup; anchors are spaced 16 entries apart
  std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(t * 255.0 / 16.0), 15);
  while (k < 15 && t > anchor_position(k + 1)) ++k;
  const double a = anchor_position(k), b = anchor_position(k + 1);
  const float f = static_cast<float>((t - a) / (b - a));
  const Rgb& p = table[k];
  const Rgb& q = table[k + 1];
  return {p.r + f * (q.r - p.r), p.g + f * (q.g - p.g), p.b + f * (q.b - p.b)};
}

}  // namespace slosh::render
