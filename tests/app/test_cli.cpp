// The real `slosh` binary: exit statuses, messages and the run directory contract (docs/DESIGN.md
// section 4).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/app/shell_command.h"
#include "tests/render/gif_info.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using shell::quote;
using shell::Result;

Result slosh(const std::string& args) {
  return shell::run("cd " + quote(SLOSH_SOURCE_DIR) + " && " + quote(SLOSH_BINARY) + " " + args);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(SLOSH_BINARY)) << "slosh not built: " << SLOSH_BINARY;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // a space in the path: run directories with spaces must work
    dir_ = fs::temp_directory_path() /
           ("slosh cli " + std::string(info->name()) + " " + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(Cli, HelpAndBadArguments) {
  const Result help = slosh("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("run"), std::string::npos);
  EXPECT_NE(help.output.find("render"), std::string::npos);
  EXPECT_EQ(slosh("").status, 2);
  EXPECT_EQ(slosh("run").status, 2);
  EXPECT_EQ(slosh("run scenes/hydrostatic.json --threads 0").status, 2);
  const Result run_help = slosh("run --help");
  EXPECT_EQ(run_help.status, 0);
  EXPECT_NE(run_help.output.find("--set"), std::string::npos);
}

TEST_F(Cli, BadSceneExitsTwoNamingFileAndKey) {
  const fs::path scene = dir_ / "bad.json";
  std::ofstream(scene) << R"({"time": {"end": 1}, "tank": {"width": 0.6, "height": 0.3},
    "fluid": {"density": 1000, "viscosity": 1e-6, "blocks": []},
    "solids": [{"min": [0.3, 0], "max": [0.304, 0.05], "poisson_ratio": 0.7}]})";
  const Result r = slosh("run " + quote(scene.string()) + " --no-render --out " +
                         quote((dir_ / "out").string()));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(scene.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("key \"solids.0.poisson_ratio\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// A solid whose faces are not the lattice's cell faces runs, and says how the fluid sees it.
TEST_F(Cli, SolidOffTheLatticeRunsWithAWarning) {
  const fs::path scene = dir_ / "offset.json";
  std::ofstream(scene) << R"({"time": {"end": 0.004}, "tank": {"width": 0.1, "height": 0.08},
    "fluid": {"density": 1000, "viscosity": 1e-6, "blocks": [{"min": [0, 0], "max": [0.1, 0.04]}]},
    "solids": [{"min": [0.05, 0], "max": [0.054, 0.02], "clamp": ["bottom"]}]})";
  const fs::path out = dir_ / "out";
  const Result r =
      slosh("run " + quote(scene.string()) + " --no-render --out " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning: " + scene.string() + ": key \"solids.0\""), std::string::npos)
      << r.output;
  const json run = json::parse(read(out / "run.json"));
  ASSERT_EQ(run["warnings"].size(), 1u);
  EXPECT_NE(run["warnings"][0].get<std::string>().find("from x = 0.0480 to 0.0520 m"),
            std::string::npos)
      << run["warnings"];
}

TEST_F(Cli, MissingSceneAndUnknownSetExitTwo) {
  Result r = slosh("run scenes/no_such_scene.json --no-render");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no_such_scene.json"), std::string::npos) << r.output;
  r = slosh("run scenes/hydrostatic.json --set tank.wdith=1 --no-render");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("key \"tank.wdith\""), std::string::npos) << r.output;
  r = slosh("run scenes/hydrostatic.json --set time.end=-1 --no-render");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("key \"time.end\""), std::string::npos) << r.output;
}

TEST_F(Cli, AutoPressureSolverTakesMultigridFromTenThousandParticles) {
  const fs::path out = dir_ / "fine";
  const Result r = slosh(
      "run scenes/hydrostatic.json --set resolution.l0=0.002 --set time.end=0.001 --no-render "
      "--out " +
      quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json run = json::parse(read(out / "run.json"));
  const long ppe = run["particles"]["fluid"].get<long>() + run["particles"]["wall"].get<long>();
  EXPECT_GE(ppe, 10000);
  EXPECT_EQ(run["pressure_solver"], "amg");
}

TEST_F(Cli, ShortHydrostaticRunWritesTheContract) {
  const fs::path out = dir_ / "run dir";
  const Result r =
      slosh("run scenes/hydrostatic.json --set time.end=0.02 --no-render --threads 2 --out " +
            quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;

  const json run = json::parse(read(out / "run.json"));
  EXPECT_EQ(run["status"], "ok");
  EXPECT_TRUE(run["version"].is_string());
  EXPECT_EQ(run["scene"]["name"], "hydrostatic");
  EXPECT_EQ(run["scene"]["pressure"]["solver"], "auto");
  EXPECT_EQ(run["pressure_solver"], "mic");  // 4 mm: under 10,000 PPE particles
  EXPECT_DOUBLE_EQ(run["scene"]["time"]["end"].get<double>(), 0.02);
  EXPECT_TRUE(run["scene"]["tank"]["motion"].is_null());
  EXPECT_EQ(run["scene"]["render"]["width"], 1280);  // defaults filled in
  EXPECT_FALSE(run["scene"].contains("extends"));
  EXPECT_GE(run["timing"]["wall_s"].get<double>(), 0);
  EXPECT_GT(run["timing"]["steps"].get<long>(), 0);
  EXPECT_GE(run["timing"]["simulated_s"].get<double>(), 0.02 - 1e-12);
  EXPECT_GT(run["particles"]["fluid"].get<long>(), 1000);
  EXPECT_EQ(run["particles"]["solid"].get<long>(), 0);
  EXPECT_GT(run["particles"]["wall"].get<long>(), 0);
  EXPECT_GT(run["n0"].get<double>(), 0);
  EXPECT_GT(run["lambda"].get<double>(), 0);
  EXPECT_TRUE(run["warnings"].empty()) << run["warnings"];

  std::ifstream probes(out / "probes.csv");
  std::string header, line;
  std::getline(probes, header);
  EXPECT_EQ(header,
            "t,roll_deg,tip_dx,tip_dy,wave_right,wave_left,p_right,broken_bonds,kinetic_energy");
  int rows = 0;
  double first_t = -1;
  while (std::getline(probes, line)) {
    if (line.empty()) continue;
    if (rows == 0) first_t = std::stod(line.substr(0, line.find(',')));
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 8) << line;
    ++rows;
  }
  EXPECT_EQ(first_t, 0.0);
  EXPECT_GE(rows, 3);  // t = 0, 0.01, 0.02
  EXPECT_TRUE(fs::exists(out / "snapshots" / "particles_000000.vtp"));
  EXPECT_TRUE(fs::exists(out / "snapshots" / "particles.pvd"));
}

TEST_F(Cli, DamBreakWritesFrontColumn) {
  const fs::path out = dir_ / "dam";
  const Result r = slosh(
      "run scenes/dam_break.json --set time.end=0.005 --set resolution.l0=0.008 "
      "--no-render --out " +
      quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream probes(out / "probes.csv");
  std::string header;
  std::getline(probes, header);
  EXPECT_EQ(header,
            "t,roll_deg,tip_dx,tip_dy,wave_right,wave_left,p_right,broken_bonds,"
            "kinetic_energy,front_x");
}

TEST_F(Cli, RenderOfAMissingRunFails) {
  const Result r = slosh("render " + quote((dir_ / "nothing here").string()));
  EXPECT_NE(r.status, 0) << r.output;
}

TEST_F(Cli, SimulationFailureExitsThreeAndKeepsTheRun) {
  // a 20 ms step throws the dam-break column out of the tank within a few steps
  const fs::path out = dir_ / "fail";
  const Result r = slosh(
      "run scenes/dam_break.json --set time.fixed_dt=0.02 --set resolution.l0=0.01 "
      "--no-render --checkpoint-every 1e-9 --out " +
      quote(out.string()));
  ASSERT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("failed at t = "), std::string::npos) << r.output;
  const json run = json::parse(read(out / "run.json"));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_TRUE(run["error"].is_string());
  EXPECT_GT(run["timing"]["steps"].get<long>(), 0);
  std::ifstream probes(out / "probes.csv");
  std::string line;
  int lines = 0;
  while (std::getline(probes, line)) ++lines;
  EXPECT_GE(lines, 2);  // header and the row at t = 0
  EXPECT_TRUE(fs::exists(out / "snapshots" / "particles.pvd"));
  EXPECT_TRUE(fs::exists(out / "snapshots" / "particles_failed.vtp")) << r.output;
  // written after every step here (--checkpoint-every 1e-9): a failure never removes it
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
}

// --resume continues from DIR/checkpoint.bin: a finished run is extended to a later time.end,
// and a run whose outputs went past its last checkpoint (as a stopped one does) is cut back to
// it; both end bitwise as the run straight through. Another scene's checkpoint is refused.
TEST_F(Cli, ResumeContinuesARunAsIfItHadRunThrough) {
  const std::string scene =
      "run scenes/baffle_les.json --no-render -j 1 --set time.fixed_dt=2e-4 "
      "--set output.probe_interval=4e-4 --set output.snapshot_interval=2e-3 ";
  const fs::path a = dir_ / "a", b = dir_ / "b";
  const std::string to_a = " --out " + quote(a.string()), to_b = " --out " + quote(b.string());
  Result r = slosh(scene + "--set time.end=0.004" + to_a);
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(fs::exists(a / "checkpoint.bin"));  // the end state, for extending the run
  fs::copy_file(a / "checkpoint.bin", dir_ / "at_0.004.bin");

  r = slosh(scene + "--set time.end=0.008 --set fluid.viscosity=1e-5 --resume" + to_a);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint.bin: belongs to another scene"), std::string::npos)
      << r.output;
  r = slosh(scene + "--set time.end=0.008 --resume --out " + quote((dir_ / "none").string()));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no checkpoint to resume"), std::string::npos) << r.output;

  r = slosh(scene + "--set time.end=0.008 --resume" + to_a);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resuming at t = 0.004"), std::string::npos) << r.output;
  ASSERT_EQ(slosh(scene + "--set time.end=0.008" + to_b).status, 0);
  EXPECT_EQ(read(a / "probes.csv"), read(b / "probes.csv"));

  // stopped after its checkpoint at 0.004 s: probes and snapshots of 0.004-0.008 s are ahead of it
  fs::copy_file(dir_ / "at_0.004.bin", a / "checkpoint.bin", fs::copy_options::overwrite_existing);
  std::ofstream(a / "snapshots" / "particles_000009.vtp") << "a stale snapshot";
  r = slosh(scene + "--set time.end=0.008 --resume" + to_a);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read(a / "probes.csv"), read(b / "probes.csv"));
  EXPECT_FALSE(fs::exists(a / "snapshots" / "particles_000009.vtp"));
  int snapshots = 0;
  for (const auto& e : fs::directory_iterator(b / "snapshots")) {
    ++snapshots;
    EXPECT_EQ(read(a / "snapshots" / e.path().filename()), read(e.path())) << e.path();
  }
  EXPECT_EQ(snapshots, 6);  // t = 0, 2, 4, 6, 8 ms and particles.pvd
  const json ra = json::parse(read(a / "run.json")), rb = json::parse(read(b / "run.json"));
  EXPECT_EQ(ra["timing"]["steps"], rb["timing"]["steps"]);
  EXPECT_EQ(ra["outputs"], rb["outputs"]);
}

#ifdef SLOSH_WITH_RENDER
TEST_F(Cli, RunRendersFramesAndVideo) {
  const fs::path out = dir_ / "rendered";
  const Result r = slosh(
      "run scenes/hydrostatic.json --set time.end=0.04 --set render.width=160 "
      "--set render.height=90 --out " +
      quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_000000.png")) << r.output;
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_000001.png")) << r.output;  // t = 0, 1/30 s
  EXPECT_TRUE(fs::exists(out / "video.mp4")) << r.output;
  EXPECT_EQ(json::parse(read(out / "run.json"))["outputs"]["render"], "ok");

  // render again, another field, in the tank frame
  const Result again =
      slosh("render " + quote(out.string()) + " --field speed --frame tank --gif --gif-width 80");
  EXPECT_EQ(again.status, 0) << again.output;
  const gif_test::GifInfo gif = gif_test::read_gif_info((out / "video.gif").string());
  EXPECT_TRUE(gif.valid);
  EXPECT_EQ(gif.width, 80);
  EXPECT_EQ(gif.height, 45);
  EXPECT_EQ(slosh("render " + quote(out.string()) + " --gif-width 5").status, 2);
}
#endif

#ifdef SLOSH_WITH_RENDER
namespace {

// The frames/*.png of a run directory, by name
std::map<std::string, std::string> frame_files(const fs::path& run) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(run / "frames"))
    files[e.path().filename().string()] = read(e.path());
  return files;
}

}  // namespace

// The frames `slosh run` draws while it goes (probe rows up to each frame's time only) are the
// ones `slosh render` draws from the finished run directory, byte for byte; so are those of a
// resumed run, whose earlier snapshots it draws again, and those of the run straight through.
TEST_F(Cli, FramesDrawnDuringTheRunEqualThoseOfALaterRender) {
  const std::string scene =
      "run scenes/baffle_les.json -j 1 --set time.fixed_dt=2e-4 --set output.probe_interval=4e-4 "
      "--set output.snapshot_interval=2e-3 --set render.width=320 --set render.height=180 ";
  const fs::path a = dir_ / "a", b = dir_ / "b";
  Result r = slosh(scene + "--set time.end=0.008 --out " + quote(a.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const json run = json::parse(read(a / "run.json"));
  EXPECT_EQ(run["outputs"]["render"], "ok");
  EXPECT_GT(run["timing"]["render_thread_s"].get<double>(), 0);
  EXPECT_GE(run["timing"]["render_wait_s"].get<double>(), 0);
  const std::map<std::string, std::string> during = frame_files(a);
  ASSERT_EQ(during.size(), 5u) << r.output;  // t = 0, 2, 4, 6, 8 ms: one frame per snapshot
  EXPECT_EQ(during.begin()->first, "frame_000000.png");
  EXPECT_EQ(during.rbegin()->first, "frame_000004.png");
  EXPECT_GT(fs::file_size(a / "video.mp4"), 0u);
  EXPECT_TRUE(fs::exists(a / "plots" / "tip.png"));
  EXPECT_FALSE(fs::exists(a / "live.png"));  // frames/ has them all

  r = slosh("render " + quote(a.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(frame_files(a) == during) << "a frame of the run differs from slosh render's";

  r = slosh(scene + "--set time.end=0.004 --out " + quote(b.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  r = slosh(scene + "--set time.end=0.008 --resume --out " + quote(b.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(frame_files(b) == during)
      << "a resumed run's frames differ from the run straight through";
}

// A renderer that cannot write its frames does not stop the run: snapshots, probes and run.json
// are kept and the exit status is the renderer's (2: the frames directory cannot be made).
TEST_F(Cli, RenderFailureKeepsTheRun) {
  const fs::path out = dir_ / "no frames";
  fs::create_directories(out);
  std::ofstream(out / "frames") << "a file where the frames directory goes";
  const Result r = slosh(
      "run scenes/hydrostatic.json --set time.end=0.04 --set render.width=160 "
      "--set render.height=90 --out " +
      quote(out.string()));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("rendering failed"), std::string::npos) << r.output;
  const json run = json::parse(read(out / "run.json"));
  EXPECT_EQ(run["status"], "ok");
  EXPECT_EQ(run["outputs"]["render"], "failed (status 2)");
  EXPECT_EQ(run["outputs"]["snapshot_count"], 2);  // t = 0, 1/30 s
  EXPECT_TRUE(fs::exists(out / "snapshots" / "particles_000001.vtp"));
  EXPECT_GE(run["outputs"]["probe_rows"].get<long>(), 5);
  EXPECT_FALSE(fs::exists(out / "video.mp4"));
}

// A failing simulation stops its render thread: the run ends with status 3, not a hang.
TEST_F(Cli, SimulationFailureWithFramesExitsThree) {
  const fs::path out = dir_ / "fail";
  const Result r = slosh(
      "run scenes/dam_break.json --set time.fixed_dt=0.02 --set resolution.l0=0.01 "
      "--set render.width=160 --set render.height=90 --out " +
      quote(out.string()));
  ASSERT_EQ(r.status, 3) << r.output;
  const json run = json::parse(read(out / "run.json"));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_EQ(run["outputs"]["render"], "skipped");
  EXPECT_TRUE(fs::exists(out / "snapshots" / "particles_failed.vtp"));
}
#endif
