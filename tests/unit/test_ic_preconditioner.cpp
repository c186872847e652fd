// MIC(0) preconditioned CG (sim/fluid/ic_preconditioner.h) on the MPS Laplacian of a square
// particle lattice (tests/unit/ppe_lattice.h).
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/fluid/ic_preconditioner.h"
#include "sim/fluid/pressure_solver.h"
#include "tests/unit/ppe_lattice.h"

namespace {

using namespace slosh;

using slosh::testing::lattice_laplacian;
using slosh::testing::random_vector;
using slosh::testing::view_of;

// M^-1 is symmetric positive definite bitwise-symmetric enough for CG
TEST(Mic, PreconditionerIsSymmetricPositiveDefinite) {
  const Eigen::SparseMatrix<double> A = lattice_laplacian(40);
  IcPreconditioner mic;
  mic.compute(view_of(A));
  const Eigen::Index n = A.rows();
  for (unsigned seed = 0; seed < 3; ++seed) {
    const Eigen::VectorXd u = random_vector(n, 10 + seed), v = random_vector(n, 20 + seed);
    Eigen::VectorXd Bu(n), Bv(n);
    mic.apply(u.data(), Bu.data());
    mic.apply(v.data(), Bv.data());
    const double a = v.dot(Bu), b = u.dot(Bv);
    EXPECT_NEAR(a, b, 1e-12 * (std::abs(a) + std::abs(b)));
    EXPECT_GT(u.dot(Bu), 0.0);
  }
}

// omega = 1 without the pivot guard: M = L D L^T keeps A's row sums (M^-1 A 1 = 1)
TEST(Mic, FullyModifiedFactorKeepsTheRowSums) {
  const Eigen::SparseMatrix<double> A = lattice_laplacian(30);
  IcOptions o;
  o.omega = 1;
  o.sigma = 0;
  IcPreconditioner mic(o);
  mic.compute(view_of(A));
  const Eigen::Index n = A.rows();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n), Aones = A * ones;
  Eigen::VectorXd z(n);
  mic.apply(Aones.data(), z.data());
  EXPECT_LT((z - ones).cwiseAbs().maxCoeff(), 1e-9);
}

// the solve agrees with CHOLMOD; its iteration count grows about sqrt(2) per halving of the
// spacing (24^2 to 96^2: 14 to 28), IC(0)'s (omega = 0) and Eigen's incomplete Cholesky's about
// 2 (15 to 47, 12 to 40), so on the finest lattice MIC(0) takes the fewest
TEST(Mic, SolvesLikeCholmodInFewerIterationsThanIcZero) {
  auto chol = make_pressure_solver(PressureSolverKind::Cholmod, 1e-12);
  auto mic = make_pressure_solver(PressureSolverKind::Mic, 1e-10);
  auto eigen_ic = make_pressure_solver(PressureSolverKind::Cg, 1e-10);
  std::vector<int> its;
  for (int side : {24, 48, 96}) {
    const Eigen::SparseMatrix<double> A = lattice_laplacian(side);
    const Eigen::VectorXd b = random_vector(A.rows(), 7) + Eigen::VectorXd::Ones(A.rows());
    Eigen::VectorXd x_chol = Eigen::VectorXd::Zero(A.rows()), x = x_chol, x_eigen = x_chol,
                    x_ic0 = x_chol;
    chol->solve(A, b, x_chol);
    mic->solve(A, b, x);
    eigen_ic->solve(A, b, x_eigen);
    EXPECT_LT((x - x_chol).norm() / x_chol.norm(), 1e-8) << side;
    IcOptions o;
    o.omega = 0;
    IcPreconditioner ic0(o);
    ic0.compute(view_of(A));
    const PcgResult r0 = ic_pcg(view_of(A), ic0, b, x_ic0, 1e-10, 10000);
    ASSERT_TRUE(r0.converged);
    std::printf("%d^2: MIC(0) %d, IC(0) %d, Eigen's IC %d iterations\n", side,
                mic->last_iterations(), r0.iterations, eigen_ic->last_iterations());
    if (side == 96) {
      EXPECT_LT(mic->last_iterations(), r0.iterations);
      EXPECT_LT(mic->last_iterations(), eigen_ic->last_iterations());
    }
    its.push_back(mic->last_iterations());
  }
  EXPECT_LE(its[2], 2 * its[0]);
}

// a warm start at the solution takes no iteration
TEST(Mic, WarmStartAtTheSolutionTakesNoIteration) {
  const Eigen::SparseMatrix<double> A = lattice_laplacian(12);
  auto mic = make_pressure_solver(PressureSolverKind::Mic, 1e-8);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  mic->solve(A, b, x);
  EXPECT_GT(mic->last_iterations(), 0);
  mic->solve(A, b, x);
  EXPECT_EQ(mic->last_iterations(), 0);
}

}  // namespace
