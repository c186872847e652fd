// The study runner behind the validation tables (app/scene_study.h): its progress reports.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scene_study.h"

namespace {

TEST(SceneStudy, ReportsProgressAndStopsAtTheEnd) {
  std::vector<double> times;
  const auto r = slosh::app::run_study(
      std::string(SLOSH_SOURCE_DIR) + "/scenes/hydrostatic.json", {"time.end=0.01"},
      [&](double t, double t_end, double wall_s) {
        EXPECT_DOUBLE_EQ(t_end, 0.01);
        EXPECT_GE(wall_s, 0);
        times.push_back(t);
      },
      0);  // every step
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  ASSERT_EQ(static_cast<long>(times.size()), r.steps);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_GT(times[k], times[k - 1]);
  EXPECT_NEAR(times.back(), 0.01, 1e-9);
  EXPECT_EQ(r.wave_right.t.size(), times.size());
}

}  // namespace
