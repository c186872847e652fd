#include "sim/core/particle_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace slosh {
namespace {

bool inside(const Rect& r, double x, double y) {
  return x >= r.min.x() && x < r.max.x() && y >= r.min.y() && y < r.max.y();
}

void check_rect(const Rect& r, const std::string& key, double w, double h) {
  const double tol = 1e-9;
  if (!(r.max.x() > r.min.x() && r.max.y() > r.min.y()))
    throw std::invalid_argument("key \"" + key + "\": max must exceed min");
  if (r.min.x() < -tol || r.min.y() < -tol || r.max.x() > w + tol || r.max.y() > h + tol)
    throw std::invalid_argument("key \"" + key + "\": rectangle lies outside the tank");
}

}  // namespace

ParticleState build_particles(const SceneDesc& sc, TankLayout& layout) {
  const double l0 = sc.l0;
  if (!(l0 > 0)) throw std::invalid_argument("key \"resolution.l0\": must be positive");
  layout.cells_x = static_cast<int>(std::lround(sc.tank_width / l0));
  layout.cells_y = static_cast<int>(std::lround(sc.tank_height / l0));
  if (layout.cells_x < 4 || layout.cells_y < 4)
    throw std::invalid_argument("key \"resolution.l0\": tank is less than 4 particles wide");
  layout.width = layout.cells_x * l0;
  layout.height = layout.cells_y * l0;
  for (std::size_t k = 0; k < sc.fluid_blocks.size(); ++k)
    check_rect(sc.fluid_blocks[k], "fluid.blocks." + std::to_string(k), sc.tank_width,
               sc.tank_height);
  for (std::size_t k = 0; k < sc.walls.size(); ++k)
    check_rect(sc.walls[k], "walls." + std::to_string(k), sc.tank_width, sc.tank_height);
  for (std::size_t k = 0; k < sc.solids.size(); ++k)
    check_rect(sc.solids[k].rect, "solids." + std::to_string(k), sc.tank_width, sc.tank_height);

  std::vector<Eigen::Vector2d> pos;
  std::vector<Kind> kind;
  auto add = [&](double x, double y, Kind k) {
    pos.emplace_back(x, y);
    kind.push_back(k);
  };
  const int layers = 3;  // re = 2.1 l0 reaches 2 cells behind the wall layer
  const int nx = layout.cells_x, ny = layout.cells_y;

  // tank walls: Chebyshev distance (in cells) from the interior picks wall or dummy
  for (int j = -layers; j < ny + layers; ++j)
    for (int i = -layers; i < nx + layers; ++i) {
      const int li = i < 0 ? -i : (i >= nx ? i - nx + 1 : 0);
      const int lj = j < 0 ? -j : (j >= ny ? j - ny + 1 : 0);
      const int layer = std::max(li, lj);
      if (layer == 0) continue;
      const double x = (i + 0.5) * l0, y = (j + 0.5) * l0;
      add(x, y, layer == 1 ? Kind::Wall : Kind::Dummy);
      if (layer == 1 && i == nx && j >= 0 && j < ny)
        layout.right_wall.push_back(static_cast<int>(pos.size()) - 1);
    }

  // interior lattice: extra walls, solid markers, fluid
  layout.solid_markers.assign(sc.solids.size(), {});
  layout.still_level = 0;
  // the lattice's fill height: rows whose centres lie below the block's top
  for (const auto& b : sc.fluid_blocks)
    layout.still_level = std::max(layout.still_level, std::ceil(b.max.y() / l0 - 0.5) * l0);
  int fluid = 0;
  const bool shaped = sc.surface_wave_start == SurfaceWaveStart::Shape;
  const double wave_amplitude = sc.surface_wave_amplitude;
  const double wave_k = sc.surface_wave_mode * M_PI / layout.width;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * l0, y = (j + 0.5) * l0;
      bool placed = false;
      for (const auto& w : sc.walls) {
        if (!inside(w, x, y)) continue;
        // depth below the rectangle's surface, in cells: only 3 layers matter
        const double depth = std::min({x - w.min.x(), w.max.x() - x, y - w.min.y(), w.max.y() - y});
        const int layer = static_cast<int>(depth / l0);
        if (layer < layers) add(x, y, layer == 0 ? Kind::Wall : Kind::Dummy);
        placed = true;
        break;
      }
      if (placed) continue;
      for (std::size_t k = 0; k < sc.solids.size(); ++k)
        if (inside(sc.solids[k].rect, x, y)) {
          add(x, y, Kind::Solid);
          layout.solid_markers[k].push_back(static_cast<int>(pos.size()) - 1);
          placed = true;
          break;
        }
      if (placed) continue;
      for (const auto& b : sc.fluid_blocks) {
        // the wave's crest rises above the block's top, so the block is tested below its surface
        const double top = b.max.y() + (shaped ? wave_amplitude * std::cos(wave_k * x) : 0.0);
        if (x < b.min.x() || x >= b.max.x() || y < b.min.y() || y >= std::max(top, b.max.y()))
          continue;
        if (y < top) {
          add(x, y, Kind::Fluid);
          ++fluid;
        }
        break;
      }
    }
  for (std::size_t k = 0; k < sc.solids.size(); ++k) {
    if (layout.solid_markers[k].empty())
      throw std::invalid_argument(
          "key \"solids." + std::to_string(k) +
          "\": thinner than one fluid spacing l0 (it holds no lattice site)");
    const Rect& r = sc.solids[k].rect;
    const int d = r.max.x() - r.min.x() <= r.max.y() - r.min.y() ? 0 : 1;  // across the thickness
    double lo = 1e30, hi = -1e30;
    for (int m : layout.solid_markers[k]) {
      lo = std::min(lo, pos[static_cast<std::size_t>(m)](d) - 0.5 * l0);
      hi = std::max(hi, pos[static_cast<std::size_t>(m)](d) + 0.5 * l0);
    }
    if (std::abs(lo - r.min(d)) > 1e-3 * l0 || std::abs(hi - r.max(d)) > 1e-3 * l0) {
      char msg[400];
      std::snprintf(msg, sizeof msg,
                    "key \"solids.%zu\": the fluid sees this solid %.2f mm thick from %c = %.4f "
                    "to %.4f m (the lattice cells its rectangle holds at l0 = %g m), the solid is "
                    "%.2f mm thick from %.4f to %.4f m: put its faces on multiples of l0",
                    k, 1e3 * (hi - lo), d == 0 ? 'x' : 'y', lo, hi, l0, 1e3 * (r.max(d) - r.min(d)),
                    r.min(d), r.max(d));
      layout.warnings.emplace_back(msg);
    }
  }
  if (fluid == 0)
    throw std::invalid_argument("key \"fluid.blocks\": no fluid particle in the tank");

  ParticleState s;
  s.resize(static_cast<Eigen::Index>(pos.size()));
  for (std::size_t k = 0; k < pos.size(); ++k) {
    s.x.col(static_cast<Eigen::Index>(k)) = pos[k];
    s.kind[k] = kind[k];
  }
  s.spacing.setConstant(l0);
  if (!shaped && wave_amplitude != 0) {
    // the standing wave a cos(k x) sin(omega t) at t = 0: phi = (a omega / k) cosh(k y) / sinh(k H)
    // cos(k x), omega^2 = g k tanh(k H), H the highest block's top above the floor
    double depth = 0;
    for (const auto& b : sc.fluid_blocks) depth = std::max(depth, b.max.y());
    const double omega = std::sqrt(sc.gravity * wave_k * std::tanh(wave_k * depth));
    const double scale = wave_amplitude * omega / std::sinh(wave_k * depth);
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      if (s.kind[i] != Kind::Fluid) continue;
      const double x = s.x(0, i), y = s.x(1, i);
      s.v(0, i) = -scale * std::cosh(wave_k * y) * std::sin(wave_k * x);
      s.v(1, i) = scale * std::sinh(wave_k * y) * std::cos(wave_k * x);
    }
  }
  std::sort(layout.right_wall.begin(), layout.right_wall.end(),
            [&](int a, int b) { return s.x(1, a) < s.x(1, b); });
  return s;
}

}  // namespace slosh
