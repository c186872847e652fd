// The collision correction (sim/fluid/collision.h; Yang et al. 2018, Eqs. 28-31) on pairs of
// particles: an approaching pair closer than the distance exchanges momentum along the line of
// centres with restitution e (momentum conserved, the normal relative velocity reversed and scaled
// by e), moves by dt times its velocity change; separating or distant pairs are left alone; an
// immovable (wall) particle reflects a fluid particle.
#include <gtest/gtest.h>

#include <vector>

#include "sim/core/neighbour_grid.h"
#include "sim/fluid/collision.h"

namespace slosh {
namespace {

constexpr double kL0 = 0.004;

struct Pair {
  Eigen::Matrix2Xd x{2, 2}, v{2, 2};
  Eigen::VectorXd mass{Eigen::VectorXd::Constant(2, 1.0)};
  std::vector<char> movable{1, 1};
  std::vector<Kind> kind{Kind::Fluid, Kind::Fluid};
  CollisionSettings set{0.5 * kL0, 0.5 * kL0, 0.2, 1e-3};

  // runs the correction, returns the pairs it saw
  int collide() {
    NeighbourList nl;
    nl.set_box(Eigen::Vector2d(-0.1, -0.1), Eigen::Vector2d(0.1, 0.1), 2.1 * kL0, 3.1 * kL0);
    nl.build(x);
    Eigen::Matrix2Xd scratch;
    return collision_correction(nl, kind, movable, mass, set, x, v, scratch);
  }
};

// two particles 0.3 l0 apart on a line at angle a, closing at speed 2u along it
Pair head_on(double a, double u) {
  Pair p;
  const Eigen::Vector2d e(std::cos(a), std::sin(a));
  p.x.col(0) = -0.15 * kL0 * e;
  p.x.col(1) = 0.15 * kL0 * e;
  p.v.col(0) = u * e;
  p.v.col(1) = -u * e;
  return p;
}

TEST(Collision, ApproachingEqualPairReversesItsRelativeVelocityTimesRestitution) {
  const double a = 0.3, u = 0.2;
  Pair p = head_on(a, u);
  const Eigen::Matrix2Xd x0 = p.x, v0 = p.v;
  EXPECT_EQ(p.collide(), 2);  // the pair, seen from each side
  const Eigen::Vector2d e(std::cos(a), std::sin(a));
  EXPECT_NEAR((p.v.col(0) - p.v.col(1)).dot(e), -p.set.restitution * 2 * u, 1e-12);
  EXPECT_NEAR((p.v.col(0) + p.v.col(1)).norm(), 0.0, 1e-12);  // momentum
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR((p.x.col(i) - x0.col(i) - p.set.dt * (p.v.col(i) - v0.col(i))).norm(), 0.0, 1e-15);
}

TEST(Collision, UnequalMassesKeepTheirMomentumAndTangentialVelocity) {
  Pair p = head_on(0.0, 0.1);
  p.mass << 1.0, 3.0;
  p.v.col(0).y() = 0.05;  // tangential: untouched
  const Eigen::Vector2d before = p.mass[0] * p.v.col(0) + p.mass[1] * p.v.col(1);
  p.collide();
  const Eigen::Vector2d after = p.mass[0] * p.v.col(0) + p.mass[1] * p.v.col(1);
  EXPECT_NEAR((after - before).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.v(1, 0), 0.05);
  EXPECT_NEAR(p.v(0, 0) - p.v(0, 1), -p.set.restitution * 0.2, 1e-12);
}

TEST(Collision, SeparatingOrDistantPairsAreLeftAlone) {
  Pair apart = head_on(0.0, -0.2);  // moving away from each other
  const Eigen::Matrix2Xd v0 = apart.v, x0 = apart.x;
  EXPECT_EQ(apart.collide(), 0);
  EXPECT_TRUE(apart.v == v0);
  EXPECT_TRUE(apart.x == x0);
  Pair far = head_on(0.0, 0.2);
  far.set.distance = 0.2 * kL0;  // closer than the pair's 0.3 l0
  EXPECT_EQ(far.collide(), 0);
}

TEST(Collision, WallParticleReflectsAFluidParticleAndStaysPut) {
  Pair p = head_on(0.0, 0.2);
  p.v.col(1).setZero();
  p.movable[1] = 0;  // a wall particle: infinite mass
  p.kind[1] = Kind::Wall;
  const Eigen::Vector2d wall_x = p.x.col(1);
  EXPECT_EQ(p.collide(), 1);
  EXPECT_NEAR(p.v(0, 0), -p.set.restitution * 0.2, 1e-12);
  EXPECT_TRUE(p.v.col(1).isZero());
  EXPECT_TRUE(p.x.col(1) == wall_x);
}

// the wall distance holds against wall and dummy particles only: at 0.8 l0 a fluid particle
// approaching a wall particle is reflected with wall_distance 0.9 l0, a fluid partner or a solid
// marker at the same distance is left alone with distance 0.7 l0
TEST(Collision, WallDistanceActsOnWallAndDummyParticlesOnly) {
  for (Kind other : {Kind::Wall, Kind::Dummy, Kind::Solid, Kind::Fluid}) {
    Pair p;
    p.x.col(0) << 0, 0;
    p.x.col(1) << 0.8 * kL0, 0;
    p.v.col(0) << 0.3, 0;
    p.v.col(1).setZero();
    p.set.distance = 0.7 * kL0;
    p.set.wall_distance = 0.9 * kL0;
    p.kind[1] = other;
    p.movable[1] = other == Kind::Fluid;
    const bool wall = other == Kind::Wall || other == Kind::Dummy;
    EXPECT_EQ(p.collide(), wall ? 1 : 0) << static_cast<int>(other);
    EXPECT_NEAR(p.v(0, 0), wall ? -p.set.restitution * 0.3 : 0.3, 1e-12);
  }
}

}  // namespace
}  // namespace slosh
