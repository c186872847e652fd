// Checkpoints (Simulation::save_state / load_state, state_io.h): a run resumed from its saved
// state continues bitwise as the uninterrupted run, also after bonds broke (the damage changes
// the solid's bonds and the coupling's stencils), and a checkpoint of another scene is refused.
// The neighbour lists' skin (resolution.neighbour_skin) and the number of threads are held to the
// same standard: bitwise. Renumbering the fluid particles (resolution.renumber_interval) changes a
// run by round-off only.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/scene_loader.h"
#include "sim/fluid/pressure_solver.h"
#include "sim/simulation.h"
#include "sim/solid/elastic_solid.h"

namespace slosh {
namespace {

// the damage scene with bonds that break under the baffle's own weight in its first steps; the
// fluid renumbered every 10 steps, so that the runs below cross renumberings
SceneDesc breaking_baffle() {
  return app::load_scene(
             SLOSH_SOURCE_DIR "/scenes/baffle_damage.json",
             {"solids.0.break_strain=2e-4", "time.dt_max=5e-4", "resolution.renumber_interval=10"})
      .desc;
}

void expect_same(const Simulation& a, const Simulation& b) {
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.dt(), b.dt());
  EXPECT_TRUE(a.state().x == b.state().x);
  EXPECT_TRUE(a.state().v == b.state().v);
  EXPECT_TRUE(a.state().p == b.state().p);
  ASSERT_EQ(a.solid_count(), b.solid_count());
  for (int k = 0; k < a.solid_count(); ++k) {
    EXPECT_TRUE(a.solid(k).x() == b.solid(k).x());
    EXPECT_TRUE(a.solid(k).v() == b.solid(k).v());
    EXPECT_EQ(a.solid(k).broken_bonds(), b.solid(k).broken_bonds());
    EXPECT_EQ(a.solid(k).intact_bonds(), b.solid(k).intact_bonds());
  }
  EXPECT_EQ(a.probes().tip_dx, b.probes().tip_dx);
  EXPECT_EQ(a.probes().p_right, b.probes().p_right);
}

TEST(Checkpoint, ResumedRunIsBitwiseTheUninterruptedOneAfterBondsBroke) {
  const SceneDesc sc = breaking_baffle();
  Simulation whole(sc);
  for (int k = 0; k < 15; ++k) whole.step();
  ASSERT_GT(whole.solid(0).broken_bonds(), 0) << "the test needs bonds broken before the save";
  const int broken_at_save = whole.solid(0).broken_bonds();
  std::stringstream saved;
  whole.save_state(saved);
  for (int k = 0; k < 15; ++k) whole.step();
  EXPECT_GT(whole.solid(0).broken_bonds(), broken_at_save) << "and more breaking after it";

  Simulation resumed(sc);
  resumed.load_state(saved, "saved state");
  EXPECT_EQ(resumed.steps(), 15);
  for (int k = 0; k < 15; ++k) resumed.step();
  expect_same(whole, resumed);
}

// The MIC(0) factor and the AMG hierarchy are reused over several steps
// (pressure.preconditioner_interval): a save between two builds carries them, so the resumed run
// preconditions as the straight one does
TEST(Checkpoint, ResumedRunIsBitwiseBetweenPreconditionerBuilds) {
  for (PressureSolverKind kind : {PressureSolverKind::Mic, PressureSolverKind::Amg}) {
    SCOPED_TRACE(kind == PressureSolverKind::Mic ? "mic" : "amg");
    SceneDesc sc = breaking_baffle();
    sc.pressure_solver = kind;
    ASSERT_GT(sc.preconditioner_interval, 3) << "the save below falls between two builds";
    const int before_save = sc.preconditioner_interval + 3, after = 2 * sc.preconditioner_interval;
    Simulation whole(sc);
    for (int k = 0; k < before_save; ++k) whole.step();
    std::stringstream saved;
    whole.save_state(saved);
    for (int k = 0; k < after; ++k) whole.step();

    Simulation resumed(sc);
    resumed.load_state(saved, "saved state");
    for (int k = 0; k < after; ++k) resumed.step();
    expect_same(whole, resumed);
  }
}

TEST(NeighbourSkin, RunIsBitwiseTheSameWithAnySkin) {
  SceneDesc searched = breaking_baffle(), reused = searched;
  searched.neighbour_skin = 0;  // a search at every use
  reused.neighbour_skin = 0.5;
  Simulation a(searched), b(reused);
  for (int k = 0; k < 30; ++k) a.step(), b.step();
  ASSERT_GT(a.solid(0).broken_bonds(), 0) << "the test means to cover broken bonds too";
  EXPECT_EQ(a.neighbour_builds(), 1 + 3 + 3 * 30);  // with the renumberings' at steps 0, 10, 20
  EXPECT_LT(b.neighbour_builds(), 1 + 30) << "the skin should have saved most searches";
  expect_same(a, b);
}

TEST(Threads, RunIsBitwiseTheSameOnOneAndTwoThreads) {
  const SceneDesc sc = breaking_baffle();
  const int before = omp_get_max_threads();
  Simulation one(sc), two(sc);
  omp_set_num_threads(1);
  for (int k = 0; k < 15; ++k) one.step();
  omp_set_num_threads(2);
  for (int k = 0; k < 15; ++k) two.step();
  omp_set_num_threads(before);
  ASSERT_GT(one.solid(0).broken_bonds(), 0) << "the test means to cover broken bonds too";
  expect_same(one, two);
}

// the fluid's positions in lexicographic order: what is left when the numbering is taken away
std::vector<std::pair<double, double>> fluid_positions(const Simulation& sim) {
  const ParticleState& s = sim.state();
  std::vector<std::pair<double, double>> out;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s.kind[i] == Kind::Fluid) out.emplace_back(s.x(0, i), s.x(1, i));
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Renumbering, ChangesTheRunOnlyByRoundOff) {
  SceneDesc plain =
                app::load_scene(SLOSH_SOURCE_DIR "/scenes/baffle_les.json", {"time.dt_max=5e-4"})
                    .desc,
            renumbered = plain;
  plain.renumber_interval = 0;
  renumbered.renumber_interval = 10;
  Simulation a(plain), b(renumbered);
  for (int k = 0; k < 40; ++k) a.step(), b.step();
  EXPECT_FALSE(a.state().x == b.state().x) << "the renumbering should have moved particles";
  const auto pa = fluid_positions(a), pb = fluid_positions(b);
  ASSERT_EQ(pa.size(), pb.size());
  double worst = 0;
  for (std::size_t k = 0; k < pa.size(); ++k)
    worst = std::max(
        {worst, std::abs(pa[k].first - pb[k].first), std::abs(pa[k].second - pb[k].second)});
  const Probes qa = a.probes(), qb = b.probes();
  ASSERT_TRUE(qa.tip_dx && qb.tip_dx);
  std::printf(
      "after 40 steps: positions differ by %.3g m at most, tip_dx by %.3g m, p_right by "
      "%.3g Pa\n",
      worst, std::abs(*qa.tip_dx - *qb.tip_dx), std::abs(qa.p_right - qb.p_right));
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(*qa.tip_dx, *qb.tip_dx, 1e-9);
  EXPECT_NEAR(qa.p_right, qb.p_right, 1e-4);
  EXPECT_EQ(a.time(), b.time());
}

std::string load_error(const SceneDesc& into, const std::string& data) {
  Simulation sim(into);
  std::istringstream in(data);
  try {
    sim.load_state(in, "ck.bin");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, RefusesAnotherSceneAndATruncatedFile) {
  const SceneDesc sc = breaking_baffle();
  Simulation sim(sc);
  sim.step();
  std::ostringstream saved;
  sim.save_state(saved);
  const std::string data = saved.str();

  SceneDesc no_solid = sc;
  no_solid.solids.clear();
  EXPECT_NE(load_error(no_solid, data).find("ck.bin: 1 solids where the scene has 0"),
            std::string::npos);
  SceneDesc finer = sc;
  finer.l0 = 0.005;
  EXPECT_NE(load_error(finer, data).find("another scene?"), std::string::npos);
  // cut inside a scalar or inside an array (the MIC factor is most of the file after one step)
  for (const std::size_t cut : {data.size() / 2, data.size() - 4}) {
    const std::string error = load_error(sc, data.substr(0, cut));
    EXPECT_TRUE(error.find("ck.bin: ends early") != std::string::npos ||
                error.find("ck.bin: corrupt array length") != std::string::npos)
        << error;
  }
  EXPECT_NE(load_error(sc, "garbage").find("ck.bin:"), std::string::npos);
  EXPECT_EQ(load_error(sc, data), "");
}

}  // namespace
}  // namespace slosh
