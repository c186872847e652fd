// MIC(0) preconditioned CG (sim/fluid/ic_preconditioner.h) on the MPS Laplacian of a square
// particle lattice (tests/unit/ppe_lattice.h).
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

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
  slosh::testing::expect_symmetric_positive_definite(
      [&](const double* r, double* z) { mic.apply(r, z); }, A.rows(), 10);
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

// The lattice's unknowns column by column, the band of four columns in the middle moved last,
// as the PPE orders them (pressure_poisson.h): the two halves share no entry.
struct BandedLattice {
  Eigen::SparseMatrix<double> A;
  int left_end = 0, right_end = 0;
};

BandedLattice banded_lattice(int side) {
  const int band = 4, first = side / 2 - band / 2;
  const Eigen::SparseMatrix<double> lattice = lattice_laplacian(side);  // row-major sites
  std::vector<int> order;  // sites (x, y) by column of x: below the band, above it, the band
  for (int pass = 0; pass < 3; ++pass)
    for (int x = 0; x < side; ++x) {
      const int part = x < first ? 0 : x >= first + band ? 1 : 2;
      if (part != pass) continue;
      for (int y = 0; y < side; ++y) order.push_back(y * side + x);
    }
  Eigen::PermutationMatrix<Eigen::Dynamic> perm(side * side);
  for (int k = 0; k < side * side; ++k) perm.indices()[order[k]] = k;
  BandedLattice out;
  out.A = lattice.twistedBy(perm);
  out.A.makeCompressed();
  out.left_end = first * side;
  out.right_end = (side - band) * side;
  return out;
}

// The factor treats the two halves as blocks: bitwise the same on one and two threads, and the
// same iterations as the sequential factor of that order.
TEST(Mic, TwoBlocksAndTheirBandSolveAlikeOnAnyThreads) {
  const BandedLattice L = banded_lattice(48);
  const Eigen::VectorXd b = random_vector(L.A.rows(), 7);
  auto solve = [&](int left_end, int right_end, int threads, int& iterations) {
    IcPreconditioner mic;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(L.A.rows());
#ifdef _OPENMP
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
#endif
    mic.compute(view_of(L.A), left_end, right_end);
    const PcgResult res = ic_pcg(view_of(L.A), mic, b, x, 1e-10, 1000);
#ifdef _OPENMP
    omp_set_num_threads(before);
#endif
    EXPECT_TRUE(res.converged);
    iterations = res.iterations;
    return x;
  };
  const int n = static_cast<int>(L.A.rows());
  int one = 0, two = 0, whole = 0;
  const Eigen::VectorXd x1 = solve(L.left_end, L.right_end, 1, one);
  const Eigen::VectorXd x2 = solve(L.left_end, L.right_end, 2, two);
  const Eigen::VectorXd xw = solve(n, n, 1, whole);
  EXPECT_EQ(one, two);
  EXPECT_EQ(0, std::memcmp(x1.data(), x2.data(), sizeof(double) * x1.size()));
  EXPECT_EQ(one, whole);
  EXPECT_LE((xw - x1).norm(), 1e-8 * xw.norm());
  // blocks that do share an entry are not taken as blocks: the same factor as one block
  int wrong = 0;
  const Eigen::VectorXd xx = solve(L.left_end + L.A.rows() / 4, L.right_end, 2, wrong);
  EXPECT_EQ(wrong, whole);
  EXPECT_EQ(0, std::memcmp(xx.data(), xw.data(), sizeof(double) * xw.size()));
}

// A factor carried to the next matrix: the lattice's weights changed by up to 5 %, its rows in
// another order, and two of the rows new (no old row): the carried factor stays symmetric
// positive definite and takes at most a quarter more iterations than the new matrix's own factor.
TEST(Mic, CarriedFactorPreconditionsTheNextMatrixNearlyAsWell) {
  const int side = 40, n = side * side;
  const Eigen::SparseMatrix<double> A0 = lattice_laplacian(side);
  IcPreconditioner old_factor;
  old_factor.compute(view_of(A0));
  // the next matrix: the weights w_ij (1 + 0.05 s_ij), s_ij = s_ji in [-1, 1], the diagonal
  // following; its row k is the old row old_of[k]
  const Eigen::VectorXd noise = random_vector(n, 5);
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(n);
  for (int c = 0; c < n; ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A0, c); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (r == c) continue;
      const double w = it.value() * (1 + 0.025 * (noise[r] + noise[c]));
      t.emplace_back(r, c, w);
      diag[r] -= w;
    }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, diag[i] + A0.col(i).sum());
  Eigen::SparseMatrix<double> B(n, n);
  B.setFromTriplets(t.begin(), t.end());
  std::vector<int> old_of(n);  // the old rows in another order: blocks of 7 reversed
  for (int k = 0; k < n; ++k) old_of[k] = k;
  for (int k = 0; k + 7 <= n; k += 7) std::reverse(old_of.begin() + k, old_of.begin() + k + 7);
  Eigen::PermutationMatrix<Eigen::Dynamic> perm(n);
  for (int k = 0; k < n; ++k) perm.indices()[old_of[k]] = k;
  Eigen::SparseMatrix<double> A1;
  A1 = B.twistedBy(perm);
  A1.makeCompressed();
  std::vector<int> old_row(old_of);
  old_row[3] = old_row[n / 2] = -1;  // particles that were on the surface before

  const CarriedIc carried(old_factor, view_of(A1), old_row);
  slosh::testing::expect_symmetric_positive_definite(
      [&](const double* r, double* z) { carried.apply(r, z); }, n, 30);
  const Eigen::VectorXd b = random_vector(n, 9);
  Eigen::VectorXd x_carried = Eigen::VectorXd::Zero(n), x_own = Eigen::VectorXd::Zero(n);
  const PcgResult with_carried = ic_pcg(view_of(A1), carried, b, x_carried, 1e-10, 1000);
  IcPreconditioner own;
  own.compute(view_of(A1));
  const PcgResult with_own = ic_pcg(view_of(A1), own, b, x_own, 1e-10, 1000);
  ASSERT_TRUE(with_carried.converged);
  ASSERT_TRUE(with_own.converged);
  EXPECT_LE(4 * with_carried.iterations, 5 * with_own.iterations);
  EXPECT_LE((x_carried - x_own).norm(), 1e-8 * x_own.norm());
  std::printf("carried factor: %d iterations, the matrix's own: %d\n", with_carried.iterations,
              with_own.iterations);
}

// The factor saved and read back applies bitwise as before; a cut file is refused.
TEST(Mic, FactorSavedAndLoadedAppliesBitwiseTheSame) {
  const BandedLattice L = banded_lattice(30);
  IcPreconditioner mic;
  mic.compute(view_of(L.A), L.left_end, L.right_end);
  std::stringstream saved;
  StateWriter w(saved);
  mic.save(w);
  const std::string bytes = saved.str();
  IcPreconditioner back;
  std::stringstream in(bytes);
  StateReader r(in, "saved factor");
  back.load(r);
  const Eigen::VectorXd v = random_vector(L.A.rows(), 2);
  Eigen::VectorXd z1(L.A.rows()), z2(L.A.rows());
  mic.apply(v.data(), z1.data());
  back.apply(v.data(), z2.data());
  EXPECT_EQ(0, std::memcmp(z1.data(), z2.data(), sizeof(double) * z1.size()));
  std::stringstream cut(bytes.substr(0, bytes.size() / 2));
  StateReader rc(cut, "cut factor");
  IcPreconditioner none;
  EXPECT_THROW(none.load(rc), std::runtime_error);
}

// Timing of the factor and one application on the banded lattice of the 4 mm tank's size, on the
// threads OpenMP has: `slosh_unit_tests --gtest_also_run_disabled_tests --gtest_filter=*TimeFactor`
TEST(Mic, DISABLED_TimeFactor) {
  const BandedLattice L = banded_lattice(77);
  const int n = static_cast<int>(L.A.rows());
  for (bool blocks : {false, true}) {
    IcPreconditioner mic;
    const Eigen::VectorXd r = random_vector(n, 3);
    Eigen::VectorXd z(n);
    double best_f = 1e9, best_a = 1e9;
    for (int rep = 0; rep < 20; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < 20; ++k)
        mic.compute(view_of(L.A), blocks ? L.left_end : n, blocks ? L.right_end : n);
      const auto t1 = std::chrono::steady_clock::now();
      for (int k = 0; k < 200; ++k) mic.apply(r.data(), z.data());
      const auto t2 = std::chrono::steady_clock::now();
      best_f = std::min(best_f, std::chrono::duration<double, std::milli>(t1 - t0).count() / 20);
      best_a = std::min(best_a, std::chrono::duration<double, std::milli>(t2 - t1).count() / 200);
    }
    std::printf("%s: factor %.3f ms, apply %.3f ms (%d rows, %d nonzeros)\n",
                blocks ? "two blocks" : "one block", best_f, best_a, n,
                static_cast<int>(L.A.nonZeros()));
  }
}
