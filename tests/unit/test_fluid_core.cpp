// Unit tests of the fluid modules: kernel constants, neighbour lists, MPS operators, PPE matrix,
// the two pressure solvers, tank motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "sim/core/kernel.h"
#include "sim/core/neighbour_grid.h"
#include "sim/core/particle_setup.h"
#include "sim/core/tank_motion.h"
#include "sim/fluid/mps_operators.h"
#include "sim/fluid/pressure_poisson.h"
#include "sim/fluid/pressure_solver.h"
#include "sim/fluid/smagorinsky.h"
#include "sim/probes.h"
#include "tests/test_scenes.h"

namespace slosh {
namespace {

constexpr double kL0 = 0.004;

TEST(Kernel, WeightAndCutoff) {
  EXPECT_DOUBLE_EQ(kernel_weight(0.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(kernel_weight(1.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(kernel_weight(1.5, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(kernel_weight(0.0, 1.0), 0.0);
}

TEST(Kernel, ReferenceConstantsMatchHandSums) {
  // re = 2.1 l0 reaches 4 sites at l0, 4 at sqrt(2) l0 and 4 at 2 l0
  const double w1 = 2.1 - 1, w2 = 2.1 / std::sqrt(2.0) - 1, w3 = 2.1 / 2 - 1;
  const double n0 = 4 * (w1 + w2 + w3);
  const double lambda = 4 * (w1 * 1 + w2 * 2 + w3 * 4) * kL0 * kL0 / n0;
  const KernelConstants k = reference_constants(kL0, 2.1 * kL0);
  EXPECT_NEAR(k.n0, n0, 1e-12);
  EXPECT_NEAR(k.lambda, lambda, 1e-18);
  EXPECT_NEAR(k.n0, 6.5397, 1e-4);
}

// particles on a (2m+1)^2 lattice around the origin; the centre one is index `centre`
struct Lattice {
  Eigen::Matrix2Xd x;
  std::vector<Kind> kind;
  int centre = 0;
};
Lattice make_lattice(int m) {
  Lattice l;
  const int side = 2 * m + 1;
  l.x.resize(2, side * side);
  int k = 0;
  for (int j = -m; j <= m; ++j)
    for (int i = -m; i <= m; ++i) {
      if (i == 0 && j == 0) l.centre = k;
      l.x.col(k++) = Eigen::Vector2d(i * kL0, j * kL0);
    }
  l.kind.assign(static_cast<std::size_t>(side * side), Kind::Fluid);
  return l;
}

NeighbourList list_for(const Eigen::Matrix2Xd& x, double re, double re_lap, double skin = 0) {
  NeighbourList nl;
  nl.set_box(Eigen::Vector2d(-0.1, -0.1), Eigen::Vector2d(0.1, 0.1), re, re_lap, skin);
  nl.build(x);
  return nl;
}

// count particles scattered uniformly over [-0.05, 0.05]^2
Eigen::Matrix2Xd random_cloud(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  Eigen::Matrix2Xd x(2, count);
  for (int i = 0; i < count; ++i) x.col(i) = Eigen::Vector2d(u(rng), u(rng));
  return x;
}

TEST(NeighbourList, MatchesBruteForce) {
  std::mt19937 rng(7);
  const Eigen::Matrix2Xd x = random_cloud(rng, 600);
  const double re = 2.1 * kL0, re_lap = 3.1 * kL0;
  const NeighbourList nl = list_for(x, re, re_lap);
  for (int i = 0; i < 600; ++i) {
    std::set<int> expected, got;
    for (int j = 0; j < 600; ++j)
      if (j != i && (x.col(j) - x.col(i)).norm() < re_lap) expected.insert(j);
    for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
      got.insert(nb->j);
      const double r = (x.col(nb->j) - x.col(i)).norm();
      EXPECT_NEAR(nb->w, kernel_weight(r, re), 1e-12);
      EXPECT_NEAR(nb->w_lap, kernel_weight(r, re_lap), 1e-12);
    }
    ASSERT_EQ(got, expected) << "particle " << i;
  }
}

// With a skin the list is searched only when a particle has moved half the skin since the last
// search; in between update() refreshes, and the list must still hold every pair within re_lap
// with its weights, sorted by j.
TEST(NeighbourList, SkinKeepsTheListExactUntilAParticleMovedHalfOfIt) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(-1, 1);
  const int count = 500;
  Eigen::Matrix2Xd x = random_cloud(rng, count);
  const double re = 2.1 * kL0, re_lap = 3.1 * kL0, skin = 0.4 * kL0;
  NeighbourList nl = list_for(x, re, re_lap, skin);
  const Eigen::Matrix2Xd x_built = x;
  auto expect_exact = [&](const char* when) {
    for (int i = 0; i < count; ++i) {
      std::set<int> expected, got;
      for (int j = 0; j < count; ++j)
        if (j != i && (x.col(j) - x.col(i)).norm() < re_lap) expected.insert(j);
      int last = -1;
      for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
        ASSERT_GT(nb->j, last) << when << ": list of " << i << " not sorted by j";
        last = nb->j;
        const double r = (x.col(nb->j) - x.col(i)).norm();
        EXPECT_NEAR(nb->w, kernel_weight(r, re), 1e-12);
        EXPECT_NEAR(nb->w_lap, kernel_weight(r, re_lap), 1e-12);
        if (r < re_lap) got.insert(nb->j);
      }
      ASSERT_EQ(got, expected) << when << ": particle " << i;
    }
  };
  // moves of up to 0.45 of the skin in each coordinate, each particle less than skin/2 from its
  // searched place: pairs come into range, yet no search is due
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < count; ++i)
      x.col(i) = x_built.col(i) + (0.15 * (round + 1) * skin) *
                                      Eigen::Vector2d(step(rng), step(rng)) / std::sqrt(2.0);
    EXPECT_FALSE(nl.update(x)) << "searched at round " << round;
    expect_exact("refreshed");
  }
  EXPECT_EQ(nl.builds(), 1);
  x(0, 17) = x_built(0, 17) + 0.51 * skin;  // one particle past half the skin: search again
  EXPECT_TRUE(nl.update(x));
  expect_exact("searched again");
  EXPECT_EQ(nl.builds(), 2);
}

// The entries are exactly (bitwise) what the positions give: x_j - x_i, its square and
// kernel_weight (the search and the refresh compute the weights two at a time), after a search
// and after refreshes in which some particles moved (as fluid among fixed walls) or only two (as
// in a collision correction): pairs of two unmoved particles are kept, the others recomputed.
TEST(NeighbourList, EntriesAreBitwiseWhatThePositionsGive) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> step(-1, 1);
  const int count = 700;
  Eigen::Matrix2Xd x = random_cloud(rng, count);
  const double re = 2.1 * kL0, re_lap = 3.1 * kL0, skin = 0.5 * kL0;
  NeighbourList nl = list_for(x, re, re_lap, skin);
  auto expect_exact = [&](const char* when) {
    std::size_t total = 0;
    for (int i = 0; i < count; ++i) {
      total += static_cast<std::size_t>(nl.count(i));
      for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
        const double dx = x(0, nb->j) - x(0, i), dy = x(1, nb->j) - x(1, i);
        const double r2 = dx * dx + dy * dy;
        ASSERT_EQ(nb->dx, dx) << when << ": pair " << i << ", " << nb->j;
        ASSERT_EQ(nb->dy, dy) << when;
        ASSERT_EQ(nb->r2, r2) << when;
        ASSERT_EQ(nb->w, kernel_weight(std::sqrt(r2), re)) << when;
        ASSERT_EQ(nb->w_lap, kernel_weight(std::sqrt(r2), re_lap)) << when;
      }
      // the inner list: the same entries with w > 0, in the same order
      std::vector<const Neighbour*> inner, expected;
      for (auto nb = nl.inner_begin(i), end = nl.inner_end(i); nb != end; ++nb)
        inner.push_back(&*nb);
      for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb)
        if (nb->w > 0) expected.push_back(nb);
      ASSERT_EQ(inner, expected) << when << ": inner list of " << i;
    }
    EXPECT_EQ(total, nl.total()) << when;
  };
  expect_exact("searched");
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < count; ++i)
      if (round == 0 ? i % 3 == 0 : (i == 4 + round || i == 301))
        x.col(i) += 0.1 * skin * Eigen::Vector2d(step(rng), step(rng));
    EXPECT_FALSE(nl.update(x)) << "searched at round " << round;
    expect_exact(round == 0 ? "a third moved" : "two moved");
  }
}

// update_candidates keeps the candidates (not the lists) valid: every pair within re_lap among
// them, sorted, searched again only once a particle moved half the skin.
TEST(NeighbourList, CandidatesHoldEveryPairWithinTheRadiusUntilAParticleMovedHalfTheSkin) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> step(-1, 1);
  const int count = 400;
  Eigen::Matrix2Xd x = random_cloud(rng, count);
  const double re = 2.1 * kL0, re_lap = 3.1 * kL0, skin = 0.5 * kL0;
  NeighbourList nl = list_for(x, re, re_lap, skin);
  const Eigen::Matrix2Xd x_built = x;
  auto expect_covered = [&](const char* when) {
    for (int i = 0; i < count; ++i) {
      const std::vector<int> cand(nl.candidates_begin(i), nl.candidates_end(i));
      ASSERT_TRUE(std::is_sorted(cand.begin(), cand.end())) << when << ": " << i;
      for (int j = 0; j < count; ++j) {
        if (j == i || !((x.col(j) - x.col(i)).norm() < re_lap)) continue;
        ASSERT_TRUE(std::binary_search(cand.begin(), cand.end(), j))
            << when << ": pair " << i << ", " << j << " missing";
      }
    }
  };
  for (int i = 0; i < count; ++i)
    x.col(i) =
        x_built.col(i) + 0.45 * skin * Eigen::Vector2d(step(rng), step(rng)) / std::sqrt(2.0);
  EXPECT_FALSE(nl.update_candidates(x));
  expect_covered("within half the skin");
  EXPECT_EQ(nl.builds(), 1);
  x(1, 3) = x_built(1, 3) + 0.51 * skin;
  EXPECT_TRUE(nl.update_candidates(x));
  expect_covered("searched again");
  EXPECT_EQ(nl.builds(), 2);
}

TEST(NeighbourList, ParticleOutsideTheBoxIsAnError) {
  Eigen::Matrix2Xd x(2, 1);
  x.col(0) = Eigen::Vector2d(0.5, 0);
  NeighbourList nl;
  nl.set_box(Eigen::Vector2d(-0.1, -0.1), Eigen::Vector2d(0.1, 0.1), 0.01, 0.01);
  EXPECT_THROW(nl.build(x), std::runtime_error);
}

TEST(Operators, NumberDensityOfTheLatticeIsN0) {
  const Lattice l = make_lattice(4);
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  Eigen::VectorXd n(l.x.cols());
  number_density(nl, n);
  EXPECT_NEAR(n[l.centre], reference_constants(kL0, 2.1 * kL0).n0, 1e-12);
}

TEST(Operators, LaplacianOfQuadraticIsExactOnTheLattice) {
  const Lattice l = make_lattice(4);
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  const KernelConstants k = reference_constants(kL0, 3.1 * kL0);
  Eigen::Matrix2Xd v(2, l.x.cols());
  for (Eigen::Index i = 0; i < l.x.cols(); ++i) {
    const double x = l.x(0, i), y = l.x(1, i);
    v.col(i) = Eigen::Vector2d(x * x + y * y + 3 * x, 2 * x * x - y);  // Laplacians 4 and 4
  }
  const Eigen::Vector2d lap = laplacian(nl, l.kind, v, l.centre, k.lambda, k.n0);
  EXPECT_NEAR(lap.x(), 4.0, 1e-9);
  EXPECT_NEAR(lap.y(), 4.0, 1e-9);
}

// A fluid particle on the first row above a wall (rows y < 0 wall particles at rest), the fluid
// sliding uniformly along it: no-slip drags it back (the Laplacian sees the wall at rest), free
// slip (fluid.wall_slip) leaves the wall out, so a uniform slide feels no shear.
TEST(Operators, WallSlipLeavesTheWallOutOfTheLaplacian) {
  Lattice l = make_lattice(4);
  for (Eigen::Index i = 0; i < l.x.cols(); ++i)
    if (l.x(1, i) < -0.5 * kL0) l.kind[static_cast<std::size_t>(i)] = Kind::Wall;
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  const KernelConstants k = reference_constants(kL0, 3.1 * kL0);
  Eigen::Matrix2Xd v = Eigen::Matrix2Xd::Zero(2, l.x.cols());
  for (Eigen::Index i = 0; i < l.x.cols(); ++i)
    if (l.kind[static_cast<std::size_t>(i)] == Kind::Fluid) v(0, i) = 1.0;
  const Eigen::Vector2d no_slip = laplacian(nl, l.kind, v, l.centre, k.lambda, k.n0);
  const Eigen::Vector2d slip = laplacian(nl, l.kind, v, l.centre, k.lambda, k.n0, true);
  EXPECT_LT(no_slip.x(), -0.1 / (kL0 * kL0)) << "the wall at rest should drag the fluid";
  EXPECT_NEAR(no_slip.y(), 0.0, 1e-9);
  EXPECT_EQ(slip.x(), 0.0);
  EXPECT_EQ(slip.y(), 0.0);
}

TEST(Operators, GradientAndDivergenceOfLinearFieldsAreExact) {
  const Lattice l = make_lattice(4);
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  const double n0 = reference_constants(kL0, 2.1 * kL0).n0;
  Eigen::VectorXd p(l.x.cols());
  Eigen::Matrix2Xd v(2, l.x.cols());
  for (Eigen::Index i = 0; i < l.x.cols(); ++i) {
    p[i] = 1000 + 250 * l.x(0, i) - 9000 * l.x(1, i);
    v.col(i) = Eigen::Vector2d(2 * l.x(0, i) + l.x(1, i), 5 * l.x(1, i));  // div = 7
  }
  const Eigen::Vector2d g = pressure_gradient(nl, l.kind, p, l.centre, n0);
  EXPECT_NEAR(g.x(), 250, 1e-6);
  EXPECT_NEAR(g.y(), -9000, 1e-6);
  EXPECT_NEAR(divergence(nl, l.kind, v, l.centre, n0), 7.0, 1e-9);
}

// A free-surface particle: neighbours only below it, p rising with depth (so p_i is the minimum).
// The corrective matrix keeps the gradient exact; the standard d/n0 form sees about half of it.
TEST(Operators, CorrectedGradientIsExactOnAOneSidedNeighbourhood) {
  const Lattice full = make_lattice(3);
  Lattice l;
  l.x.resize(2, 0);
  for (Eigen::Index i = 0; i < full.x.cols(); ++i) {
    if (full.x(1, i) > 0.5 * kL0) continue;
    if (i == full.centre) l.centre = static_cast<int>(l.x.cols());
    l.x.conservativeResize(2, l.x.cols() + 1);
    l.x.col(l.x.cols() - 1) = full.x.col(i);
  }
  l.kind.assign(static_cast<std::size_t>(l.x.cols()), Kind::Fluid);
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  const double n0 = reference_constants(kL0, 2.1 * kL0).n0;
  Eigen::VectorXd p(l.x.cols());
  for (Eigen::Index i = 0; i < l.x.cols(); ++i) p[i] = -9000 * l.x(1, i);
  const Eigen::Vector2d g = pressure_gradient(nl, l.kind, p, l.centre, n0, true);
  EXPECT_NEAR(g.x(), 0, 1e-6);
  EXPECT_NEAR(g.y(), -9000, 1e-6);
  const Eigen::Vector2d standard = pressure_gradient(nl, l.kind, p, l.centre, n0, false);
  EXPECT_NEAR(standard.y() / -9000, 0.5, 0.1);
}

TEST(Operators, DummiesCountInDensityButNotInTheGradient) {
  Lattice l = make_lattice(3);
  for (Eigen::Index i = 0; i < l.x.cols(); ++i)
    if (l.x(1, i) < -0.5 * kL0) l.kind[i] = Kind::Dummy;
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(l.x.cols());
  for (Eigen::Index i = 0; i < l.x.cols(); ++i)
    if (l.kind[i] == Kind::Dummy) p[i] = 1e6;
  EXPECT_EQ(pressure_gradient(nl, l.kind, p, l.centre, 6.5).norm(), 0.0);
}

SceneDesc small_tank() {
  SceneDesc sc;
  sc.tank_width = 0.08;
  sc.tank_height = 0.08;
  sc.fluid_blocks.push_back({{0, 0}, {0.08, 0.04}});
  return sc;
}

// neighbours and number density of the small tank; the PPE settings of its scene
PpeSettings small_tank_ppe(const SceneDesc& sc, ParticleState& s, NeighbourList& nl) {
  const KernelConstants k = reference_constants(sc.l0, 2.1 * sc.l0);
  const KernelConstants kl = reference_constants(sc.l0, 3.1 * sc.l0);
  nl.set_box(Eigen::Vector2d(-0.02, -0.02), Eigen::Vector2d(0.1, 0.1), k.re, kl.re);
  nl.build(s.x);
  number_density(nl, s.n);
  return ppe_settings(sc, k, kl, 1e-3);
}

PpeSystem assembled_system(const SceneDesc& sc, ParticleState& s) {
  TankLayout layout;
  s = build_particles(sc, layout);
  // compress the fluid a little, so the source term is not zero
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid) s.x(1, i) *= 0.99;
  NeighbourList nl;
  PpeSettings set = small_tank_ppe(sc, s, nl);
  PpeSystem sys;
  assemble_ppe(nl, s, s.v, set, sys);
  return sys;
}

TEST(PressurePoisson, MatrixIsSymmetricWithPositiveDiagonal) {
  ParticleState s;
  const PpeSystem sys = assembled_system(small_tank(), s);
  ASSERT_GT(sys.A.rows(), 100);
  const Eigen::SparseMatrix<double> diff = sys.A - Eigen::SparseMatrix<double>(sys.A.transpose());
  EXPECT_EQ(diff.norm(), 0.0);
  for (int r = 0; r < sys.A.rows(); ++r) EXPECT_GT(sys.A.coeff(r, r), 0.0);
  // the surface row is Dirichlet: the top fluid row has no unknown
  int surface_fluid = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid && sys.surface[i]) ++surface_fluid;
  EXPECT_GE(surface_fluid, 20);
}

TEST(PressurePoisson, CholmodAndCgGiveTheSamePressure) {
  ParticleState s;
  PpeSystem sys = assembled_system(small_tank(), s);
  Eigen::VectorXd p_chol = Eigen::VectorXd::Zero(s.size()), p_cg = p_chol;
  auto chol = make_pressure_solver(PressureSolverKind::Cholmod, 1e-10);
  auto cg = make_pressure_solver(PressureSolverKind::Cg, 1e-12);
  solve_ppe(sys, *chol, p_chol);
  solve_ppe(sys, *cg, p_cg);
  ASSERT_GT(p_chol.maxCoeff(), 0.0);
  EXPECT_LT((p_chol - p_cg).norm() / p_chol.norm(), 1e-8);
  EXPECT_GT(cg->last_iterations(), 1);
}

// The unknowns in cell order are the particle order's system permuted, entry for entry, with the
// rows column of cells by column; on shuffled particles MIC(0)-CG then needs no more iterations
// than on the lattice's own order, and clearly fewer (by a third at least) than on the shuffled
// order itself.
TEST(PressurePoisson, CellOrderPermutesTheSystemAndKeepsTheSolveShort) {
  const SceneDesc sc = small_tank();
  ParticleState s;
  assembled_system(sc, s);  // the compressed lattice
  PpeSystem lattice;
  {
    NeighbourList lattice_nl;
    PpeSettings lattice_set = small_tank_ppe(sc, s, lattice_nl);
    lattice_set.order_cell = 0;
    assemble_ppe(lattice_nl, s, s.v, lattice_set, lattice);
  }
  ParticleState mixed = shuffled_particles(s, 7);
  NeighbourList nl;
  PpeSettings set = small_tank_ppe(sc, mixed, nl);
  ASSERT_EQ(set.order_cell, sc.l0);
  PpeSystem cells, particles;
  assemble_ppe(nl, mixed, mixed.v, set, cells);
  set.order_cell = 0;
  assemble_ppe(nl, mixed, mixed.v, set, particles);
  ASSERT_EQ(cells.A.rows(), particles.A.rows());
  ASSERT_EQ(cells.A.nonZeros(), particles.A.nonZeros());
  for (int r = 0; r < particles.A.rows(); ++r) {
    const int i = particles.particle_of[r], rc = cells.unknown_of[i];
    ASSERT_GE(rc, 0);
    EXPECT_EQ(cells.b[rc], particles.b[r]);
    for (Eigen::SparseMatrix<double>::InnerIterator e(particles.A, r); e; ++e)
      EXPECT_EQ(cells.A.coeff(rc, cells.unknown_of[particles.particle_of[e.index()]]), e.value());
  }
  const double x_min = mixed.x.row(0).minCoeff();
  auto column = [&](int r) {
    return std::floor((mixed.x(0, cells.particle_of[r]) - x_min) / sc.l0);
  };
  for (int r = 1; r < cells.A.rows(); ++r) EXPECT_LE(column(r - 1), column(r));
  auto iterations = [](PpeSystem& sys, Eigen::Index count) {
    auto mic = make_pressure_solver(PressureSolverKind::Mic, 1e-10);
    Eigen::VectorXd p = Eigen::VectorXd::Zero(count);
    solve_ppe(sys, *mic, p);
    return mic->last_iterations();
  };
  const int on_lattice = iterations(lattice, s.size());
  const int on_cells = iterations(cells, mixed.size());
  const int on_shuffled = iterations(particles, mixed.size());
  std::printf("MIC(0)-CG iterations: lattice order %d, cell order %d, shuffled order %d\n",
              on_lattice, on_cells, on_shuffled);
  EXPECT_LE(on_cells, on_lattice + 2);
  EXPECT_GT(2 * on_shuffled, 3 * on_cells);
}

// a relaxation time replaces the fixed gamma by dt / tau (capped at 1), whatever the source
TEST(PressurePoisson, RelaxationTimeScalesGammaWithTheStep) {
  SceneDesc sc = small_tank();
  const KernelConstants k = reference_constants(sc.l0, 2.1 * sc.l0);
  const KernelConstants kl = reference_constants(sc.l0, 3.1 * sc.l0);
  sc.pressure_gamma = 0.01;
  EXPECT_EQ(ppe_settings(sc, k, kl, 4e-4).gamma, 0.01);
  sc.pressure_relaxation_time = 0.004;
  EXPECT_DOUBLE_EQ(ppe_settings(sc, k, kl, 4e-5).gamma, 0.01);
  EXPECT_DOUBLE_EQ(ppe_settings(sc, k, kl, 4e-4).gamma, 0.1);
  EXPECT_EQ(ppe_settings(sc, k, kl, 0.01).gamma, 1.0);
}

// p = 0 belongs on the fluid's edge, l0/2 above the top row's centres: on a flat surface under
// gravity the top row takes rho g l0/2 (the hydrostatic value there); walls keep p = 0
TEST(PressurePoisson, SurfaceParticlesTakeTheHydrostaticValueHalfASpacingDown) {
  const SceneDesc sc = small_tank();
  TankLayout layout;
  ParticleState s = build_particles(sc, layout);
  NeighbourList nl;
  PpeSettings set = small_tank_ppe(sc, s, nl);
  ASSERT_EQ(set.surface_offset, 0.5 * sc.l0);  // the scene default
  Eigen::Matrix2Xd body(2, s.size());
  body.row(0).setZero();
  body.row(1).setConstant(-9.81);
  PpeSystem sys;
  assemble_ppe(nl, s, s.v, set, sys, &body);
  const double expected = 917 * 9.81 * 0.5 * sc.l0;
  int checked = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!sys.surface[i]) continue;
    if (s.kind[i] != Kind::Fluid) {
      EXPECT_EQ(sys.p_surface[i], 0.0);
      continue;
    }
    const double x = s.x(0, i);
    if (x < 3 * sc.l0 || x > sc.tank_width - 3 * sc.l0) continue;  // corners: tilted normal
    EXPECT_NEAR(sys.p_surface[i], expected, 1e-9 * expected) << "x = " << x;
    ++checked;
  }
  EXPECT_GE(checked, 10);
  // without the offset the surface is p = 0 (Eq. 11 as printed)
  set.surface_offset = 0;
  assemble_ppe(nl, s, s.v, set, sys, &body);
  EXPECT_EQ(sys.p_surface.cwiseAbs().maxCoeff(), 0.0);
  // solve_ppe hands the surface values on to the pressure gradient
  auto chol = make_pressure_solver(PressureSolverKind::Cholmod, 1e-10);
  set.surface_offset = 0.5 * sc.l0;
  assemble_ppe(nl, s, s.v, set, sys, &body);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(s.size());
  solve_ppe(sys, *chol, p);
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (sys.surface[i]) {
      EXPECT_EQ(p[i], sys.p_surface[i]);
    }
}

TEST(TankMotion, RollLawAndForces) {
  const TankMotion m(true, 4.0, 1.4, 9.81, Eigen::Vector2d(0.3, 0));
  const double t = 0.35;  // quarter period: theta = theta_max, thetadot = 0
  EXPECT_NEAR(m.theta(t), 4.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(m.theta_dot(t), 0.0, 1e-12);
  const double a = m.theta_ddot(t);
  EXPECT_NEAR(a, -4.0 * M_PI / 180 * std::pow(2 * M_PI / 1.4, 2), 1e-9);
  // at the pivot only gravity, rotated into the tank frame
  const Eigen::Vector2d g = m.acceleration(t, Eigen::Vector2d(0.3, 0), Eigen::Vector2d::Zero());
  EXPECT_NEAR(g.x(), -9.81 * std::sin(m.theta(t)), 1e-12);
  EXPECT_NEAR(g.y(), -9.81 * std::cos(m.theta(t)), 1e-12);
  // Euler term at the right wall: -thetaddot * x in y
  const Eigen::Vector2d r = m.acceleration(t, Eigen::Vector2d(0.6, 0), Eigen::Vector2d::Zero());
  EXPECT_NEAR(r.y() - g.y(), -a * 0.3, 1e-12);
  const TankMotion still;
  EXPECT_EQ(still.theta(1.0), 0.0);
}

TEST(ParticleSetup, WallsDummiesAndImpossibleGeometry) {
  SceneDesc sc = small_tank();
  TankLayout layout;
  const ParticleState s = build_particles(sc, layout);
  int fluid = 0, wall = 0, dummy = 0;
  for (auto k : s.kind) {
    fluid += k == Kind::Fluid;
    wall += k == Kind::Wall;
    dummy += k == Kind::Dummy;
  }
  EXPECT_EQ(fluid, 20 * 10);
  EXPECT_EQ(wall, 4 * 20 + 4);  // one layer around a 20 x 20 interior
  EXPECT_EQ(dummy, 4 * 22 + 4 + 4 * 24 + 4);
  EXPECT_NEAR(layout.still_level, 0.04, 1e-12);
  sc.fluid_blocks[0].max = Eigen::Vector2d(0.09, 0.04);
  EXPECT_THROW(build_particles(sc, layout), std::invalid_argument);
}

// fluid.surface_wave: the cosine's crest rises above the block's top (rows added at the left
// wall), its trough goes below it (rows left out at the right), the fluid's amount unchanged
TEST(ParticleSetup, SurfaceWaveRaisesTheCrestAndLowersTheTrough) {
  SceneDesc sc = small_tank();
  sc.surface_wave_amplitude = 1.5 * sc.l0;
  TankLayout layout;
  const ParticleState s = build_particles(sc, layout);
  int fluid = 0;
  double left_top = 0, right_top = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s.kind[i] != Kind::Fluid) continue;
    ++fluid;
    if (s.x(0, i) < sc.l0) left_top = std::max(left_top, s.x(1, i));
    if (s.x(0, i) > sc.tank_width - sc.l0) right_top = std::max(right_top, s.x(1, i));
  }
  EXPECT_EQ(fluid, 20 * 10);
  // the top row's centres: 0.038 m flat; 0.04 + 0.006 cos(pi / 40) = 0.04598 m at the left, so
  // the rows at 0.042 m; 0.03402 m at the right, the row at 0.034 m
  EXPECT_NEAR(left_top, 0.042, 1e-12);
  EXPECT_NEAR(right_top, 0.034, 1e-12);
}

// fluid.surface_wave.start = velocity: the surface flat, the mode's linear velocity field carrying
// the standing wave's whole energy, rho g a^2 W / 4 per unit width
TEST(ParticleSetup, SurfaceWaveVelocityStartCarriesTheWaveEnergy) {
  SceneDesc sc = small_tank();
  sc.surface_wave_amplitude = 0.001;
  sc.surface_wave_start = SurfaceWaveStart::Velocity;
  TankLayout layout;
  const ParticleState s = build_particles(sc, layout);
  int fluid = 0;
  double top = 0, kinetic = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s.kind[i] != Kind::Fluid) {
      EXPECT_EQ(s.v.col(i).norm(), 0.0);
      continue;
    }
    ++fluid;
    top = std::max(top, s.x(1, i));
    kinetic += 0.5 * sc.density * sc.l0 * sc.l0 * s.v.col(i).squaredNorm();
  }
  EXPECT_EQ(fluid, 20 * 10);
  EXPECT_NEAR(top, 0.038, 1e-12);
  const double energy = 0.25 * sc.density * sc.gravity * 1e-6 * sc.tank_width;
  EXPECT_NEAR(kinetic / energy, 1.0, 0.03);
}

// The fluid sees a solid as the cells of the lattice sites inside it: the paper's baffle, its
// faces on cell faces at l0 = 4 mm, is seen as itself; at 3 mm as two 3 mm columns (6 mm), and
// 1.5 mm to the left it was seen 1.5 mm off its centre. Both run, with a warning naming the key.
TEST(ParticleSetup, WarnsWhenTheFluidSeesASolidThickerOrShifted) {
  SceneDesc sc = oil_tank();
  sc.solids = {paper_baffle()};
  TankLayout layout;
  build_particles(sc, layout);
  EXPECT_TRUE(layout.warnings.empty());
  EXPECT_EQ(layout.solid_markers[0].size(), 14u);
  sc.l0 = 0.003;
  layout = {};
  build_particles(sc, layout);
  ASSERT_EQ(layout.warnings.size(), 1u);
  EXPECT_NE(layout.warnings[0].find("solids.0"), std::string::npos) << layout.warnings[0];
  EXPECT_NE(layout.warnings[0].find("6.00 mm thick"), std::string::npos) << layout.warnings[0];
  sc.l0 = 0.004;
  sc.solids[0].rect.min.x() -= 0.0015;
  sc.solids[0].rect.max.x() -= 0.0015;
  layout = {};
  build_particles(sc, layout);
  ASSERT_EQ(layout.warnings.size(), 1u);
  EXPECT_NE(layout.warnings[0].find("from x = 0.3040 to 0.3080 m"), std::string::npos)
      << layout.warnings[0];
}

}  // namespace
}  // namespace slosh

namespace slosh {
namespace {

// Smagorinsky: for a linear shear u = g y the eddy viscosity is (Cs Delta)^2 |S| = (Cs Delta)^2 g
TEST(Smagorinsky, EddyViscosityOfLinearShear) {
  const Lattice l = make_lattice(5);
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  const double n0 = reference_constants(kL0, 2.1 * kL0).n0;
  const double shear = 3.0, cs = 0.12, delta = kL0;
  Eigen::Matrix2Xd v(2, l.x.cols());
  for (Eigen::Index i = 0; i < l.x.cols(); ++i) v.col(i) = Eigen::Vector2d(shear * l.x(1, i), 0);
  SpsField f;
  smagorinsky_stress(nl, l.kind, v, n0, cs, delta, f);
  const double expected = cs * delta * cs * delta * shear;
  EXPECT_NEAR(f.nu_t[l.centre] / expected, 1.0, 0.05);
  EXPECT_NEAR(f.tau(1, l.centre), expected * shear, 0.05 * expected * shear);  // 2 nu_t S_xy
  // a uniform stress field has no divergence: no force in the interior
  EXPECT_NEAR(sps_force(nl, l.kind, f, l.centre, n0).norm(), 0.0, 1e-9);
}

TEST(Smagorinsky, ZeroConstantGivesNoStress) {
  const Lattice l = make_lattice(3);
  const NeighbourList nl = list_for(l.x, 2.1 * kL0, 3.1 * kL0);
  Eigen::Matrix2Xd v = Eigen::Matrix2Xd::Random(2, l.x.cols());
  SpsField f;
  smagorinsky_stress(nl, l.kind, v, 6.5, 0.0, kL0, f);
  EXPECT_EQ(f.nu_t.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(sps_force(nl, l.kind, f, l.centre, 6.5).norm(), 0.0);
}

// The right-wall sensor reads the mean over its face of the wall pressure, interpolated linearly
// between the wall particles: a linear profile gives its value at the centre, a spike on one
// particle is spread by the face (a point between two particles reads the interpolant).
TEST(Probes, WallSensorAveragesOverItsFace) {
  ParticleState s;
  const int n = 10;
  s.resize(n);
  TankLayout layout;
  layout.width = 0.04;
  layout.height = n * kL0;
  for (int k = 0; k < n; ++k) {
    s.x.col(k) = Eigen::Vector2d(layout.width + 0.5 * kL0, (k + 0.5) * kL0);
    s.kind[k] = Kind::Wall;
    s.p[k] = 1000 - 5e4 * s.x(1, k);  // linear in y
    s.n[k] = 1;
    layout.right_wall.push_back(k);
  }
  ProbeSettings set;
  set.l0 = kL0;
  set.sensor_y = 0.015;
  for (double size : {0.0, 0.002, 0.006, 0.012}) {
    set.sensor_size = size;
    EXPECT_NEAR(measure_fluid_probes(s, layout, set).p_right, 1000 - 5e4 * 0.015, 1e-9) << size;
  }
  for (int k = 0; k < n; ++k) s.p[k] = 0;
  s.p[3] = 800;  // the particle at y = 14 mm
  set.sensor_size = 0;
  EXPECT_NEAR(measure_fluid_probes(s, layout, set).p_right, 0.75 * 800, 1e-9);
  // a face of 6 mm over [12, 18] mm: the hat of height 800 on [10, 18] mm integrates to
  // 1200 + 1600 Pa mm over 6 mm
  set.sensor_size = 0.006;
  EXPECT_NEAR(measure_fluid_probes(s, layout, set).p_right, 800 * 3.5 / 6, 1e-9);
  // beyond the column's ends the pressure is held at the end particle's
  set.sensor_y = 0.001;
  set.sensor_size = 0.002;
  s.p[0] = 300;
  EXPECT_NEAR(measure_fluid_probes(s, layout, set).p_right, 300, 1e-9);
}

}  // namespace
}  // namespace slosh
