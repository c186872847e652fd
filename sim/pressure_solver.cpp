#include "pressure_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <stdexcept>

namespace slosh {
namespace {

class CholmodSolver final : public PressureSolver {
 public:
  void solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
             Eigen::VectorXd& x) override {
    llt_.compute(A);
    if (llt_.info() != Eigen::Success)
      throw std::runtime_error("CHOLMOD factorisation failed (matrix not positive definite?)");
    x = llt_.solve(b);
    iterations_ = 1;
  }
  std::string name() const override { return "cholmod"; }

 private:
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt_;
};

template <class Ordering>
class CgSolver final : public PressureSolver {
 public:
  explicit CgSolver(double tolerance) { cg_.setTolerance(tolerance); }
  void solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
             Eigen::VectorXd& x) override {
    cg_.setMaxIterations(std::max<Eigen::Index>(1000, 4 * A.rows()));
    cg_.compute(A);
    if (cg_.info() != Eigen::Success) throw std::runtime_error("incomplete Cholesky failed");
    x = cg_.solveWithGuess(b, x);
    iterations_ = static_cast<int>(cg_.iterations());
    if (cg_.info() != Eigen::Success)
      throw std::runtime_error("CG did not converge: residual " + std::to_string(cg_.error()) +
                               " after " + std::to_string(cg_.iterations()) + " iterations");
  }
  std::string name() const override { return "cg"; }

 private:
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Ordering>>
      cg_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_pressure_solver(PressureSolverKind kind, double cg_tolerance,
                                                     IcOrdering ordering) {
  if (kind == PressureSolverKind::Cg) {
    if (ordering == IcOrdering::Amd)
      return std::make_unique<CgSolver<Eigen::AMDOrdering<int>>>(cg_tolerance);
    return std::make_unique<CgSolver<Eigen::NaturalOrdering<int>>>(cg_tolerance);
  }
  return std::make_unique<CholmodSolver>();
}

}  // namespace slosh
