// The roof impact of the rolling tank without a baffle (scenes/no_baffle.json with
// collision.wall_distance = 0.9 l0, label `validation`: about 3 min): from t = 2.3 s oil runs up
// the right wall to the roof every cycle. Its first impact, over 2.2-2.6 s, measured at every
// step: the roof's wall particles stay below 6 kPa (4.0 kPa; 12.5 kPa with the scene as shipped,
// the walls' distance at collision.distance = 0.7 l0; VALIDATION.md "The roof impact").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "app/scene_loader.h"
#include "sim/simulation.h"

namespace slosh {
namespace {

TEST(RoofImpact, RoofWallPressureStaysBoundedAtTheFirstImpact) {
  const SceneDesc sc = app::load_scene(std::string(SLOSH_SOURCE_DIR) + "/scenes/no_baffle.json",
                                       {"collision.wall_distance=0.9"})
                           .desc;
  Simulation sim(sc);
  const double l0 = sc.l0;
  double width = 0, height = 0;  // the interior: the first wall layer's centres minus l0/2
  const ParticleState& s = sim.state();
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Wall) {
      width = std::max(width, s.x(0, i) - 0.5 * l0);
      height = std::max(height, s.x(1, i) - 0.5 * l0);
    }
  double roof_peak = 0, roof_peak_t = 0, dt_min = 1, dt_min_near_roof = 1, wall_peak = 0;
  while (sim.time() < 2.6) {
    const double dt = sim.dt();
    ASSERT_NO_THROW(sim.step());
    if (sim.time() < 2.2) continue;
    double vmax = 0, y_fastest = 0;
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double x = s.x(0, i), y = s.x(1, i);
      if (s.kind[i] == Kind::Fluid && s.v.col(i).norm() > vmax) {
        vmax = s.v.col(i).norm();
        y_fastest = y;
      }
      if (s.kind[i] != Kind::Wall) continue;
      if (y > height && x > 0 && x < width) {
        if (s.p[i] > roof_peak) {
          roof_peak = s.p[i];
          roof_peak_t = sim.time();
        }
      } else if ((x < 0 || x > width) && y > 0 && y < height) {
        wall_peak = std::max(wall_peak, s.p[i]);
      }
    }
    dt_min = std::min(dt_min, dt);
    if (y_fastest > height - 3 * l0) dt_min_near_roof = std::min(dt_min_near_roof, dt);
  }
  std::printf(
      "[roof] 2.2-2.6 s: roof wall particles' peak %.0f Pa (t = %.4f s), side walls' %.0f Pa; "
      "smallest step %.4f ms, %.4f ms with the fastest particle within 3 l0 of the roof\n",
      roof_peak, roof_peak_t, wall_peak, 1e3 * dt_min, 1e3 * dt_min_near_roof);
  EXPECT_GT(roof_peak, 0) << "the oil reaches the roof";
  EXPECT_LT(roof_peak, 6000);
}

}  // namespace
}  // namespace slosh
