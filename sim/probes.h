// Probe values of one output row (probes.csv), tank frame, SI units.
#pragma once

#include <optional>

namespace slosh {

struct Probes {
  double t = 0;         // s
  double roll_deg = 0;  // deg
  std::optional<double> tip_dx, tip_dy;  // m, first solid's free end minus its rest position
  double wave_right = 0, wave_left = 0;  // m, free-surface elevation at the walls above still level
  double p_right = 0;                    // Pa, right-wall sensor
  int broken_bonds = 0;
  double kinetic_energy = 0;         // J per metre of tank depth (2D)
  std::optional<double> front_x;     // m, dam-break leading edge from the left wall
};

}  // namespace slosh
