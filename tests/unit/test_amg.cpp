// Smoothed-aggregation AMG preconditioned CG (sim/fluid/amg_preconditioner.h) on the MPS Laplacian
// of a square particle lattice (tests/unit/ppe_lattice.h).
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "sim/fluid/amg_preconditioner.h"
#include "sim/fluid/pressure_solver.h"
#include "tests/unit/ppe_lattice.h"

namespace {

using namespace slosh;

using slosh::testing::lattice_laplacian;
using slosh::testing::random_vector;
using slosh::testing::view_of;

PcgResult solve_cold(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                     Eigen::VectorXd& x, double tol) {
  AmgPreconditioner amg;
  amg.setup(view_of(A));
  x.setZero(A.rows());
  return amg_pcg(view_of(A), amg, b, x, tol, 500);
}

TEST(Amg, SolvesThePoissonMatrixToTheTolerance) {
  const Eigen::SparseMatrix<double> A = lattice_laplacian(60);
  const Eigen::VectorXd b = random_vector(A.rows(), 1);
  Eigen::VectorXd x;
  AmgPreconditioner amg;
  amg.setup(view_of(A));
  EXPECT_GE(amg.levels(), 2);
  x.setZero(A.rows());
  const PcgResult res = amg_pcg(view_of(A), amg, b, x, 1e-10, 500);
  ASSERT_TRUE(res.converged);
  EXPECT_LE((b - A * x).norm(), 1e-10 * b.norm());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  const Eigen::VectorXd exact = ldlt.solve(b);
  EXPECT_LT((x - exact).norm() / exact.norm(), 1e-7);
  // the warm start from the answer needs no iteration
  const PcgResult again = amg_pcg(view_of(A), amg, b, x, 1e-10, 500);
  EXPECT_EQ(again.iterations, 0);
}

// the point of multigrid: from a 24 x 24 to a 192 x 192 lattice (64 times the unknowns) the
// iterations grow by a few at most, where incomplete-Cholesky CG's double with each halving of l0
TEST(Amg, IterationsStayFlatFromCoarseToFineLattice) {
  std::vector<int> iterations;
  for (int side : {24, 48, 96, 192}) {
    const Eigen::SparseMatrix<double> A = lattice_laplacian(side);
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
    Eigen::VectorXd x;
    const PcgResult res = solve_cold(A, b, x, 1e-10);
    ASSERT_TRUE(res.converged) << side;
    iterations.push_back(res.iterations);
  }
  for (std::size_t k = 0; k < iterations.size(); ++k)
    RecordProperty("iterations_" + std::to_string(k), iterations[k]);
  std::printf("AMG-CG iterations on 24^2 .. 192^2: %d %d %d %d\n", iterations[0], iterations[1],
              iterations[2], iterations[3]);
  EXPECT_LE(iterations.back(), iterations.front() + 8);
  // ICCG for contrast: the growth AMG is there to avoid
  auto iccg = make_pressure_solver(PressureSolverKind::Cg, 1e-10);
  std::vector<int> ic;
  for (int side : {24, 96}) {
    const Eigen::SparseMatrix<double> A = lattice_laplacian(side);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    iccg->solve(A, Eigen::VectorXd::Ones(A.rows()), x);
    ic.push_back(iccg->last_iterations());
  }
  std::printf("ICCG iterations on 24^2, 96^2: %d %d\n", ic[0], ic[1]);
  EXPECT_GT(ic[1], 2 * ic[0]);
}

TEST(Amg, PreconditionerIsSymmetricPositiveDefinite) {
  const Eigen::SparseMatrix<double> A = lattice_laplacian(80);  // 6400 rows: parallel sweeps
  AmgPreconditioner amg;
  amg.setup(view_of(A));
  ASSERT_GE(amg.levels(), 3);
  slosh::testing::expect_symmetric_positive_definite(
      [&](const double* r, double* z) { amg.apply(r, z); }, A.rows(), 10);
}

// the hierarchy of an older matrix still preconditions a newer one (a coarse operator that is
// not the Galerkin one keeps the V-cycle SPD), with the finest level's smoother on the new matrix
TEST(Amg, ReusedHierarchyStillConverges) {
  Eigen::SparseMatrix<double> A = lattice_laplacian(70);
  AmgPreconditioner amg;
  amg.setup(view_of(A));
  Eigen::SparseMatrix<double> B = A;
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(0.8, 1.25);
  Eigen::VectorXd s(B.rows());  // a symmetric change: a_ij scaled by s_i s_j
  for (Eigen::Index i = 0; i < s.size(); ++i) s[i] = u(gen);
  B = s.asDiagonal() * B * s.asDiagonal();
  amg.reset_finest(view_of(B));
  const Eigen::VectorXd b = random_vector(B.rows(), 3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(B.rows());
  const PcgResult res = amg_pcg(view_of(B), amg, b, x, 1e-10, 200);
  ASSERT_TRUE(res.converged);
  EXPECT_LE((b - B * x).norm(), 1e-10 * b.norm());
}

TEST(Amg, ResultIsBitwiseTheSameOnOneAndTwoThreads) {
  const Eigen::SparseMatrix<double> A =
      lattice_laplacian(72);  // 5184 rows: the sweeps and products run on the threads
  const Eigen::VectorXd b = random_vector(A.rows(), 7);
  const int before = omp_get_max_threads();
  Eigen::VectorXd x1, x2;
  omp_set_num_threads(1);
  const PcgResult r1 = solve_cold(A, b, x1, 1e-10);
  omp_set_num_threads(2);
  const PcgResult r2 = solve_cold(A, b, x2, 1e-10);
  omp_set_num_threads(before);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ((x1 - x2).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Amg, SolverAgreesWithCholmodOnTheLattice) {
  const Eigen::SparseMatrix<double> A = lattice_laplacian(50);
  const Eigen::VectorXd b = random_vector(A.rows(), 9);
  auto amg = make_pressure_solver(PressureSolverKind::Amg, 1e-12);
  auto chol = make_pressure_solver(PressureSolverKind::Cholmod, 1e-12);
  EXPECT_EQ(amg->name(), "amg");
  Eigen::VectorXd xa = Eigen::VectorXd::Zero(A.rows()), xc = xa;
  amg->solve(A, b, xa);
  chol->solve(A, b, xc);
  EXPECT_LT((xa - xc).norm() / xc.norm(), 1e-9);
  EXPECT_GT(amg->levels(), 1);
}

}  // namespace
