// The MPS-FSI time step (paper Fig. 1) and the state it advances. Solved in the tank frame; the
// roll of Eq. 32 enters as fictitious body forces (tank_motion.h).
#pragma once

#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/core/particles.h"
#include "sim/core/scene.h"
#include "sim/io/snapshot.h"
#include "sim/probes.h"

namespace slosh {

class ElasticSolid;
struct SolidStepCounts;

// Thrown by step() when the run cannot go on (solver failure, particles escaping, NaN).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticleCounts {
  long fluid = 0, solid = 0, wall = 0, dummy = 0;
};

struct StageTimings {  // accumulated wall seconds per stage
  double neighbours = 0, explicit_forces = 0, pressure = 0, solid = 0, correction = 0;
  long pressure_iterations = 0;  // the pressure solver's iterations, all steps
};

class Simulation {
 public:
  // Throws std::invalid_argument for impossible geometry (fluid outside the tank, overlaps).
  explicit Simulation(const SceneDesc& scene);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void step();  // advances by dt(); throws SimulationError

  // Checkpoints: the state between two steps, binary (state_io.h). load_state() on a simulation
  // built from the same scene continues bitwise as the saved one would have; it throws
  // std::runtime_error naming `what` (the file) when the data do not fit this scene.
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in, const std::string& what);

  double time() const;
  double dt() const;  // the step the next step() will take
  long steps() const;
  long neighbour_builds() const;  // neighbour searches so far (the rest of the updates refreshed)
  PressureSolverKind pressure_solver() const;  // the scene's, "auto" resolved
  double roll_deg() const;                     // at time()
  const ParticleState& state() const;
  const SceneDesc& scene() const;
  ParticleCounts counts() const;
  const StageTimings& timings() const;
  Probes probes() const;  // evaluated at time()
  // What output and rendering see: fluid, wall and dummy particles plus the solids at their own
  // (finer) spacing with stress and broken bonds. Write this, not state(), to snapshots.
  Snapshot snapshot() const;
  double n0() const;
  // Fluid particles that reached a tank wall's inner face and were put back (should stay 0).
  long wall_crossings() const;
  // What the set-up found questionable but ran with (a solid the fluid sees shifted or resized).
  const std::vector<std::string>& warnings() const;
  double lambda() const;
  // The scene's solids (in `solids` order) at their own spacing, for probes and tests.
  int solid_count() const;
  const ElasticSolid& solid(int k) const;
  // what solid k's advances did so far (the predictor's and the corrector's, elastic_solid.h)
  SolidStepCounts solid_step_counts(int k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slosh
