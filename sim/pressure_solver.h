// Linear solvers for the pressure Poisson equation behind one narrow interface: a sparse
// Cholesky factorisation (CHOLMOD, refactorised each step since the pattern changes) and an
// incomplete-Cholesky preconditioned CG warm-started from the last pressure (the paper's ICCG).
#pragma once

#include <Eigen/Sparse>
#include <memory>
#include <string>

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
  int last_iterations() const { return iterations_; }

 protected:
  int iterations_ = 0;
};

// The incomplete Cholesky factor's ordering. Natural: the particles' own order, which the tank's
// row-by-row lattice makes nearly banded and sloshing hardly scrambles; it saves the minimum-degree
// ordering that Eigen would otherwise recompute every step (the pattern changes with the
// neighbours): a cold solve in lattice order took 0.52-0.91 of the AMD one's time
// (BENCHMARKS.md, ppe-bench).
enum class IcOrdering { Natural, Amd };

std::unique_ptr<PressureSolver> make_pressure_solver(PressureSolverKind kind, double cg_tolerance,
                                                     IcOrdering ordering = IcOrdering::Natural);

}  // namespace slosh
