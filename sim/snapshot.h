// Particle snapshots as VTK PolyData (.vtp, raw appended binary) with a .pvd series file, so
// ParaView opens a run; read back by `slosh render`.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "particles.h"

namespace slosh {

struct Snapshot {
  double t = 0;         // s
  double roll_deg = 0;  // tank roll angle at t
  ParticleState state;
};

// Throws std::runtime_error when the file cannot be written or read, or (read_vtp) holds a
// particle with a non-finite position.
void write_vtp(const std::string& path, const Snapshot& snap);
Snapshot read_vtp(const std::string& path);
// entries: (time, file name relative to the .pvd)
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);
std::vector<std::pair<double, std::string>> read_pvd(const std::string& path);

// The still fluid's hydrostatic pressure p = density * gravity * (h - y) on the fluid particles of
// a state that has not been through a pressure solve yet (the first snapshot, t = 0): h is the top
// of the particle's column of fluid (the highest fluid particle within half a spacing in x, plus
// half its spacing). Other particles keep their pressure.
void fill_hydrostatic_pressure(Snapshot& snap, double density, double gravity);

}  // namespace slosh
