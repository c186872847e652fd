// Linear solvers for the pressure Poisson equation behind one narrow interface: a sparse
// Cholesky factorisation (CHOLMOD, refactorised each step since the pattern changes), an
// incomplete-Cholesky preconditioned CG warm-started from the last pressure (the paper's ICCG) and
// CG preconditioned by smoothed-aggregation multigrid (amg_preconditioner.h), also warm-started,
// whose iteration count does not grow with the resolution.
#pragma once

#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

#include "scene.h"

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
  int last_iterations() const { return iterations_; }
  // multigrid levels of the last solve (1 for the single-level solvers)
  virtual int levels() const { return 1; }

 protected:
  int iterations_ = 0;
};

// The incomplete Cholesky factor's ordering. Natural: the particles' own order, which the tank's
// row-by-row lattice makes nearly banded and sloshing hardly scrambles; it saves the minimum-degree
// ordering that Eigen would otherwise recompute every step (the pattern changes with the
// neighbours): a cold solve in lattice order took 0.52-0.91 of the AMD one's time
// (BENCHMARKS.md, ppe-bench).
enum class IcOrdering { Natural, Amd };

// Matrices solved with one AMG hierarchy before it is built anew. Runs build it for each step's
// matrix: a hierarchy carried over from earlier steps is not in a checkpoint, so a resumed run
// would precondition differently and leave the straight run's trajectory at rounding level.
// Carrying it over 10 steps kept the iterations (9.9 against 9.7 per solve in baffle_les) and
// saved most of the setup, a gain for runs that do not need bitwise resumption.
constexpr int kAmgRebuildInterval = 1;

// amg_rebuild: the AMG hierarchy is built for every amg_rebuild-th matrix and reused for those
// between (1: built for each).
std::unique_ptr<PressureSolver> make_pressure_solver(PressureSolverKind kind, double cg_tolerance,
                                                     IcOrdering ordering = IcOrdering::Natural,
                                                     int amg_rebuild = kAmgRebuildInterval);

}  // namespace slosh
