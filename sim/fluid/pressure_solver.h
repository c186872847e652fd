// Linear solvers for the pressure Poisson equation behind one narrow interface: a sparse
// Cholesky factorisation (CHOLMOD, refactorised each step since the pattern changes), an
// incomplete-Cholesky preconditioned CG warm-started from the last pressure (the paper's ICCG) and
// CG preconditioned by smoothed-aggregation multigrid (amg_preconditioner.h), also warm-started,
// whose iteration count does not grow with the resolution.
#pragma once

#include <Eigen/Sparse>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "sim/core/scene.h"
#include "sim/io/state_io.h"

namespace slosh {

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  // A symmetric positive definite (full storage). x holds the initial guess on entry.
  // Throws std::runtime_error when the solve fails.
  virtual void solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                     Eigen::VectorXd& x) = 0;
  virtual std::string name() const = 0;
  // The particle behind each row of the next matrix, for a solver that carries what it built
  // for one step's matrix over to the next ones (the unknowns change as particles reach or
  // leave the free surface).
  virtual void set_unknowns(const std::vector<int>& /*particle_of*/) {}
  // Rows [0, left_end) and [left_end, right_end) of the next matrix share no entry (the rest
  // couples them): a preconditioner may work on both blocks at once.
  virtual void set_blocks(int /*left_end*/, int /*right_end*/) {}
  // the particles took new indices (new_of_old[i]: particle i's new index) since the last matrix
  virtual void renumber(const std::vector<int>& /*new_of_old*/) {}
  int last_iterations() const { return iterations_; }
  // what the solver carries from one step's matrix to the next, for checkpoints (a solver built
  // for the same scene, with as many particles, reads it back)
  virtual void save_state(StateWriter& /*w*/) const {}
  virtual void load_state(StateReader& /*r*/, int /*particles*/) {}
  // multigrid levels of the last solve (1 for the single-level solvers)
  virtual int levels() const { return 1; }

 protected:
  int iterations_ = 0;
};

// The incomplete Cholesky factor's ordering. Natural: the PPE's own row order, column of cells
// by column (pressure_poisson.h); it saves the minimum-degree ordering that Eigen would otherwise
// recompute every step (the pattern changes with the neighbours).
enum class IcOrdering { Natural, Amd };

// Auto's choice by the PPE's particles (fluid, wall, dummy) at the start. MIC(0)-CG ("mic") needs
// fewer iterations than Eigen's incomplete Cholesky ("cg") and a cheaper factorisation; AMG-CG's
// iterations hardly grow with the resolution but each costs more: level with MIC(0) at l0 = 4 mm
// of baffle_les (5,858 particles: 4.80 against 4.85 ms a step), faster from 2 mm on (20,168:
// 27.5 against 32.2 ms; 75,567: 102 against 179 ms; BENCHMARKS.md, speed-pressure). The 4 mm
// scenes keep MIC(0), whose round-off the free-decay test was measured with (docs/DESIGN.md).
constexpr std::size_t kAmgFromParticles = 10000;
PressureSolverKind resolve_pressure_solver(PressureSolverKind kind, std::size_t ppe_particles);

// interval: the matrices solved with one preconditioner before it is built anew (the scene's
// pressure.preconditioner_interval; 1: built for each). Between, the MIC(0) factor is carried row
// by particle (ic_preconditioner.h, CarriedIc) and only the AMG hierarchy's finest level takes the
// new matrix. Either is part of the checkpoint, so a resumed run preconditions as the straight
// run does.
std::unique_ptr<PressureSolver> make_pressure_solver(PressureSolverKind kind, double cg_tolerance,
                                                     IcOrdering ordering = IcOrdering::Natural,
                                                     int interval = 10);

}  // namespace slosh
