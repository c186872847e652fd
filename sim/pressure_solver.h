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

std::unique_ptr<PressureSolver> make_pressure_solver(PressureSolverKind kind, double cg_tolerance);

}  // namespace slosh
