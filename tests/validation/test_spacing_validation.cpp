// VALIDATION.md 10 in space on the two finest spacings that represent the baffle and that the
// label affords: 4 and 2 mm. scenes/baffle_les.json over 2.8-20 s (two beat periods of the roll
// with the first sloshing mode), the amplitude at the roll's frequency and the mean of tip_dx and
// of wave_right. The amplitudes agree within 5 %; a mean sits near zero, so its difference is
// held to 5 % of the amplitude of the same probe. At 3 mm (and 1.5 mm) the baffle's faces are
// not lattice faces and the fluid sees it 6 mm (3 mm) thick instead of 4 (VALIDATION.md,
// convergence), so those spacings measure the image, not the convergence. The runs are those of
// the spacing study (bench/validation_table.cpp --study convergence --set pressure.solver=amg):
// the longest test here, about 1.5 h for the 2 mm run on one thread beside the 4 mm one.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "app/scene_study.h"
#include "tests/validation_report.h"

namespace slosh {
namespace {

constexpr double kStart = 2.8, kEnd = 20.0;  // s

app::StudyRun run_at(double l0) {
  // dt_max scales with l0, as in the spacing study (the scene's 1 ms at 4 mm)
  std::vector<std::string> sets{"time.end=" + std::to_string(kEnd), "pressure.solver=amg"};
  if (l0 != 0.004) {
    sets.push_back("resolution.l0=" + std::to_string(l0));
    sets.push_back("time.dt_max=" + std::to_string(0.25 * l0));
  }
  omp_set_num_threads(1);
  return app::run_study(std::string(SLOSH_SOURCE_DIR) + "/scenes/baffle_les.json", sets);
}

TEST(SpacingValidation, FourAndTwoMillimetresAgreeAtTheRollsFrequency) {
  app::StudyRun coarse, fine;
  std::thread other([&] { coarse = run_at(0.004); });
  fine = run_at(0.002);
  other.join();
  ASSERT_EQ(coarse.failure, "");
  ASSERT_EQ(fine.failure, "");
  const app::StudyMeasures a = app::measure(coarse, kStart), b = app::measure(fine, kStart);
  const double tip = a.tip_forced_amplitude / b.tip_forced_amplitude - 1;
  const double wave = a.wave_forced_amplitude / b.wave_forced_amplitude - 1;
  const double tip_mean = (a.tip_mean - b.tip_mean) / b.tip_forced_amplitude;
  const double wave_mean = (a.wave_right_mean - b.wave_right_mean) / b.wave_forced_amplitude;
  std::printf(
      "4 mm / 2 mm over %.1f-%.0f s: tip at the roll's frequency %.3f / %.3f mm (%+.1f %%), "
      "wave_right %.2f / %.2f mm (%+.1f %%); means: tip %+.3f / %+.3f mm, wave_right %+.2f / "
      "%+.2f mm\n",
      kStart, kEnd, 1e3 * a.tip_forced_amplitude, 1e3 * b.tip_forced_amplitude, 100 * tip,
      1e3 * a.wave_forced_amplitude, 1e3 * b.wave_forced_amplitude, 100 * wave, 1e3 * a.tip_mean,
      1e3 * b.tip_mean, 1e3 * a.wave_right_mean, 1e3 * b.wave_right_mean);
  EXPECT_LT(std::abs(tip), 0.05);
  EXPECT_LT(std::abs(wave), 0.05);
  EXPECT_LT(std::abs(tip_mean), 0.05);
  EXPECT_LT(std::abs(wave_mean), 0.05);
  const bool holds = std::abs(tip) < 0.05 && std::abs(wave) < 0.05 && std::abs(tip_mean) < 0.05 &&
                     std::abs(wave_mean) < 0.05;
  report_case(10, holds,
              "4 against 2 mm, %.1f-%.0f s: at the roll's frequency tip %+.1f %%, wave_right "
              "%+.1f %%; means differ by %+.1f and %+.1f %% of those amplitudes",
              kStart, kEnd, 100 * tip, 100 * wave, 100 * tip_mean, 100 * wave_mean);
}

}  // namespace
}  // namespace slosh
