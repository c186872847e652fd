// Fluid physics on real runs (VALIDATION.md 1 and 3; a minute or two each): hydrostatic pressure
// with either PPE source (issue 4), the free-decay period of sloshing mode 1; and the pressure of
// the released dam-break column against the t = 0+ Laplace solution (a second).
// At l0 = 4 mm with the defaults (MIC(0)-CG at 1e-8) the free-decay fit reads -1.69 % (Eigen's
// ICCG at 1e-8: -1.68 %). The wave is finer than the particles (2.3 mm against l0 = 4 mm), and the
// period moves with the solver's round-off: -1.31 % (ICCG 1e-10), -1.34 % (ICCG 1e-12), and with
// AMG-CG -0.22 % (1e-10), -1.48 % (1e-9), -3.84 % (1e-11), -3.58 % (1e-8), -2.80 % (1e-6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "app/scene_loader.h"
#include "sim/io/probe_analysis.h"
#include "sim/simulation.h"
#include "tests/test_scenes.h"
#include "tests/validation_report.h"

namespace slosh {
namespace {

bool all_fluid_inside(const Simulation& sim, double w, double h) {
  const ParticleState& s = sim.state();
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid &&
        (s.x(0, i) < 0 || s.x(0, i) > w || s.x(1, i) < 0 || s.x(1, i) > h))
      return false;
  return true;
}

// The PPE source settings of the tank scenes (scenes/base_tank.json): Eq. 34 with the
// relaxation time and divergence weight they use
void use_scenes_pressure_source(SceneDesc& sc) {
  const SceneDesc scene =
      app::load_scene(std::string(SLOSH_SOURCE_DIR) + "/scenes/hydrostatic.json").desc;
  sc.pressure_source = scene.pressure_source;
  sc.pressure_gamma = scene.pressure_gamma;
  sc.pressure_relaxation_time = scene.pressure_relaxation_time;
  sc.pressure_divergence_weight = scene.pressure_divergence_weight;
}

// Eq. 8 (relaxed), Eq. 34 as printed (gamma 0.01), or the tank scenes' form of Eq. 34
enum class SourceCase { Eq8, Eq34, Scenes };
const char* source_case_name(SourceCase c) {
  return c == SourceCase::Eq8 ? "Eq8" : c == SourceCase::Eq34 ? "Eq34" : "Scenes";
}
void set_source(SceneDesc& sc, SourceCase c) {
  if (c == SourceCase::Scenes) return use_scenes_pressure_source(sc);
  sc.pressure_source = c == SourceCase::Eq8 ? PressureSource::Density : PressureSource::Mixed;
}

// VALIDATION.md 1: p(y) = rho g (h - y), time-averaged over 1 s after settling, depth >= 5 l0
// with each PPE source (issue 4): Eq. 8 (relaxed), Eq. 34 and the scenes' Eq. 34
class Hydrostatic : public ::testing::TestWithParam<SourceCase> {};

TEST_P(Hydrostatic, PressureWithinTwoPercent) {
  SceneDesc sc = oil_tank();
  set_source(sc, GetParam());
  sc.t_end = 2.0;
  Simulation sim(sc);
  const double h = std::ceil(0.115 / sc.l0 - 0.5) * sc.l0;  // the lattice's fill height
  const int bins = 4;  // depth bins from 5 l0 down to the bottom
  std::vector<double> sum(bins, 0), expected(bins, 0);
  std::vector<long> count(bins, 0);
  double sensor_sum = 0, max_wave = 0;
  long samples = 0;
  while (sim.time() < sc.t_end) {
    sim.step();
    ASSERT_TRUE(all_fluid_inside(sim, 0.608, 0.344)) << "at t = " << sim.time();
    if (sim.time() < 1.0) continue;
    const ParticleState& s = sim.state();
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      if (s.kind[i] != Kind::Fluid) continue;
      const double depth = h - s.x(1, i);
      if (depth < 5 * sc.l0) continue;
      const int b =
          std::min(bins - 1, static_cast<int>((depth - 5 * sc.l0) / (h - 5 * sc.l0) * bins));
      sum[b] += s.p[i];
      expected[b] += sc.density * sc.gravity * depth;
      ++count[b];
    }
    const Probes p = sim.probes();
    sensor_sum += p.p_right;
    max_wave = std::max({max_wave, std::abs(p.wave_left), std::abs(p.wave_right)});
    ++samples;
  }
  double worst = 0;
  for (int b = 0; b < bins; ++b) {
    ASSERT_GT(count[b], 0);
    const double err = (sum[b] - expected[b]) / expected[b];
    std::printf("depth bin %d: mean p %.1f Pa, hydrostatic %.1f Pa, error %+.2f %%\n", b,
                sum[b] / count[b], expected[b] / count[b], 100 * err);
    EXPECT_LT(std::abs(err), 0.02) << "depth bin " << b;
    if (std::abs(err) > std::abs(worst)) worst = err;
  }
  const double sensor_expected = sc.density * sc.gravity * (h - sc.pressure_sensor_y);
  const double sensor = sensor_sum / samples;
  std::printf("right-wall sensor: %.1f Pa, hydrostatic %.1f Pa (%+.2f %%); max |wave| %.2f mm\n",
              sensor, sensor_expected, 100 * (sensor / sensor_expected - 1), 1e3 * max_wave);
  EXPECT_NEAR(sensor / sensor_expected, 1.0, 0.02);
  EXPECT_LT(max_wave, 3 * sc.l0) << "the free surface should stay flat";
  EXPECT_EQ(sim.wall_crossings(), 0);
  const double sensor_err = sensor / sensor_expected - 1;
  report_case(1,
              std::abs(worst) < 0.02 && std::abs(sensor_err) < 0.02 && max_wave < 3 * sc.l0 &&
                  sim.wall_crossings() == 0,
              "%s: worst depth bin %+.2f %%, wall sensor %+.2f %%, largest wave %.1f mm",
              GetParam() == SourceCase::Eq8    ? "Eq. 8"
              : GetParam() == SourceCase::Eq34 ? "Eq. 34"
                                               : "the scenes' Eq. 34",
              100 * worst, 100 * sensor_err, 1e3 * max_wave);
}

INSTANTIATE_TEST_SUITE_P(Sources, Hydrostatic,
                         ::testing::Values(SourceCase::Eq8, SourceCase::Eq34, SourceCase::Scenes),
                         [](const auto& p) { return source_case_name(p.param); });

// t = 0+ pressure of a column of height H and width L released at x = L from rest against a wall
// at x = 0: Laplace with p = 0 on the top and the free face, dp/dx = 0 at the wall and
// dp/dy = -rho g on the floor. p = rho g (H - y - sum_n 2 / (H k_n^2) cos(k_n y) cosh(k_n x) /
// cosh(k_n L)), k_n = (2n - 1) pi / (2 H).
double released_column_pressure(double x, double y, double L, double H, double rho_g) {
  double sum = 0;
  for (int n = 1; n <= 200; ++n) {
    const double k = (2 * n - 1) * M_PI / (2 * H);
    sum += 2 / (H * k * k) * std::cos(k * y) * std::cosh(k * x) / std::cosh(k * L);
  }
  return rho_g * (H - y - sum);
}

// The PPE with a free face: in the first steps of the dam break, before the column has moved
// (g t^2 / 2 < 0.1 mm), the pressure of the lower, inner part of the column is the t = 0+ one.
// Eq. 34 with its whole divergence term (it projects the velocity at once); measured at L/40:
// worst 7.5, 4.8, 4.0, 5.6 % in the first four 1 ms steps. The scene's half term gives half the
// pressure in the first step (worst 50, 12, 7.5, 11 %); Eq. 8 (the density source alone,
// relaxation 0.2) starts from p = 0 and rings about it: worst 100, 52, 9, 45, 58 % in the first
// five.
TEST(FluidPhysics, ReleasedColumnStartsWithTheLaplacePressure) {
  const auto scene = app::load_scene(
      std::string(SLOSH_SOURCE_DIR) + "/scenes/dam_break.json",
      {"resolution.l0=0.00365", "pressure.source=mixed", "pressure.divergence_weight=1"});
  Simulation sim(scene.desc);
  const auto& column = scene.desc.fluid_blocks.at(0);  // its left wall at min.x, floor at min.y
  const double L = column.max.x() - column.min.x(), H = column.max.y() - column.min.y();
  const double rho_g = scene.desc.density * scene.desc.gravity;
  for (int step = 0; step < 4; ++step) {
    sim.step();
    ASSERT_LE(sim.time(), 0.0041);
    const auto& s = sim.state();
    double worst = 0;
    int compared = 0;
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double x = s.x(0, i) - column.min.x(), y = s.x(1, i) - column.min.y();
      if (s.kind[i] != Kind::Fluid || x > 0.5 * L || y > 0.75 * H) continue;
      const double ref = released_column_pressure(x, y, L, H, rho_g);
      worst = std::max(worst, std::abs(s.p[i] / ref - 1));
      ++compared;
    }
    std::printf("t = %.4f s: worst relative error %.3f over %d particles\n", sim.time(), worst,
                compared);
    EXPECT_GT(compared, 1000);
    EXPECT_LT(worst, 0.10) << "t = " << sim.time();
  }
}

}  // namespace
}  // namespace slosh
