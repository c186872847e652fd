// Fluid validation against VALIDATION.md 2 (label `validation`): the dam-break surge front against
// an interFoam VOF computation of the same column released at once, as the particle model is
// (data in tests/data, copied from ../shared/data). The Koshizuka-Oka experiment, whose column was
// released by lifting a gate, is printed beside it, not asserted. VALIDATION.md 3 with the shipped
// scenes/free_decay.json (the tank scenes' source form and the default solver) and with Eq. 8;
// hydrostatic pressure is in tests/physics/test_fluid_physics.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/scene_study.h"
#include "tests/free_decay.h"
#include "tests/test_scenes.h"
#include "tests/validation_report.h"

namespace slosh {
namespace {

// VALIDATION.md 3 with the default source (Eq. 8 relaxed), period of linear theory within 2 %
// (tests/free_decay.h). Here, not in the default suite: at l0 = 4 mm the mean of three moves with
// round-off alone (for the shipped scene by 0.85 %, standard deviation, about -1.6 %), so it lands
// on either side of 2 % (VALIDATION.md, free decay).
TEST(FreeDecay, PeriodWithinTwoPercentOfLinearTheory) {
  const FreeDecayResult r = free_decay_period(oil_tank());
  ASSERT_TRUE(r.oscillated) << "no oscillation";
  EXPECT_NEAR(r.error(), 0.0, 0.02);
  report_case(
      3, std::abs(r.error()) < 0.02,
      "Eq. 8: period %+.2f %% (%.4f s, fitted from T1 on; the mean of a / h = 0.014, 0.017, "
      "0.020: %s %%)",
      100 * r.error(), r.period, r.runs.c_str());
}

// --set overrides of scenes/free_decay.json from SLOSH_FREE_DECAY_SET ("KEY=VALUE;KEY=VALUE"),
// for the studies of VALIDATION.md 'Free decay' (a round-off variant, one lead's setting)
std::vector<std::string> free_decay_overrides() {
  std::vector<std::string> sets;
  const char* text = std::getenv("SLOSH_FREE_DECAY_SET");
  std::string item;
  for (const char* c = text ? text : "";; ++c) {
    if (*c == ';' || *c == 0) {
      if (!item.empty()) sets.push_back(item);
      item.clear();
      if (*c == 0) break;
    } else {
      item += *c;
    }
  }
  return sets;
}

// VALIDATION.md 3: the free-decay period of scenes/free_decay.json within 2 % of linear theory;
// the case is reported only for the scene as shipped (no SLOSH_FREE_DECAY_SET)
TEST(FluidValidation, FreeDecayOfTheShippedSceneWithinTwoPercent) {
  const std::vector<std::string> sets = free_decay_overrides();
  for (const std::string& set : sets) std::printf("--set %s\n", set.c_str());
  const FreeDecayResult r = free_decay_period(
      app::load_scene(std::string(SLOSH_SOURCE_DIR) + "/scenes/free_decay.json", sets).desc);
  ASSERT_TRUE(r.oscillated) << "no oscillation";
  EXPECT_NEAR(r.error(), 0.0, 0.02);
  if (sets.empty())
    report_case(3, std::abs(r.error()) < 0.02,
                "scenes/free_decay.json: period %+.2f %% (%.4f s, fitted from T1 on; the mean of "
                "a / h = 0.014, 0.017, 0.020: %s %%)",
                100 * r.error(), r.period, r.runs.c_str());
}

// VALIDATION.md 2: surge front z/L against t* = t sqrt(2 g / L), within 6 % of the instantaneous-
// release VOF front up to t* = 2.5. scenes/dam_break.json at L/40 (its own l0 is 4 mm, L/36.5),
// run to t* = 2.55.
TEST(FluidPhysics, DamBreakFrontWithinSixPercentOfTheInstantReleaseVof) {
  const std::string data = std::string(SLOSH_SOURCE_DIR) + "/tests/data/";
  const auto vof =
      app::read_csv_columns(data + "dam_break_vof_instant_release.csv", "t_star", "z_over_L");
  const auto experiment = app::read_pairs_csv(data + "dam_break_koshizuka_oka_1996.csv");
  ASSERT_GE(vof.size(), 100u) << "VOF reference incomplete";
  ASSERT_GE(experiment.size(), 7u) << "experiment data incomplete";
  const app::StudyRun run = app::run_study(std::string(SLOSH_SOURCE_DIR) + "/scenes/dam_break.json",
                                           {"resolution.l0=0.00365", "time.end=0.22"});
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  ASSERT_NEAR(run.column_width, 0.146, 1e-12);
  const app::FrontComparison c = app::compare_front(run, vof, 2.5);
  ASSERT_GE(c.points.size(), 100u) << "the VOF rows up to t* = 2.5 expected";
  double worst = 0;
  for (const auto& p : c.points) {
    EXPECT_NEAR(p.error(), 0.0, 0.06)
        << "t* = " << p.t_star << ": z/L " << p.z << ", VOF " << p.z_ref;
    if (std::abs(p.error()) > std::abs(worst)) worst = p.error();
  }
  std::printf("largest difference from the VOF front up to t* = 2.5: %+.1f %%\n", 100 * worst);
  // shown, not asserted: the experiment's gate delays its front
  const app::FrontComparison e = app::compare_front(run, experiment, 2.5);
  for (const auto& p : e.points)
    std::printf("t* %.3f: z/L %.3f, experiment %.3f (%+.1f %%)\n", p.t_star, p.z, p.z_ref,
                100 * p.error());
  std::printf("front speed over t* = 1.5-2.5: %.2f sqrt(g H), VOF %.2f (inviscid bound 2)\n",
              c.speed, c.speed_ref);
  EXPECT_LT(c.speed, 2.0);  // the inviscid shallow-water front, 2 sqrt(g H)
  EXPECT_EQ(run.wall_crossings, 0);
  double worst_experiment = 0;
  for (const auto& p : e.points)
    if (std::abs(p.error()) > std::abs(worst_experiment)) worst_experiment = p.error();
  report_case(2, std::abs(worst) <= 0.06 && c.speed < 2.0,
              "L/40: largest difference from the VOF front %+.1f %% up to t* = 2.5; from the "
              "gate-released experiment up to %+.1f %% (shown, not asserted)",
              100 * worst, 100 * worst_experiment);
}

}  // namespace
}  // namespace slosh
