// scripts/paraview_open.py without ParaView (pvpython is not installed here): it compiles, the
// point arrays it reads are in the snapshots `slosh run` writes, and under a stand-in of
// paraview.simple (tests/app/paraview_stub) it builds the pipeline from a real run directory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "app/shell_command.h"

namespace fs = std::filesystem;
using shell::quote;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

const fs::path kScript = fs::path(SLOSH_SOURCE_DIR) / "scripts" / "paraview_open.py";

class ParaviewScript : public ::testing::Test {
 protected:
  void SetUp() override {
    if (shell::run("python3 --version").status != 0) GTEST_SKIP() << "python3 not installed";
    dir_ = fs::temp_directory_path() / ("slosh paraview " + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  // a short run with a baffle (solid particles in the snapshots) and a roll
  fs::path make_run() {
    const fs::path run = dir_ / "run";
    const shell::Result r = shell::run(
        quote(SLOSH_BINARY) + " run " + quote(std::string(SLOSH_SOURCE_DIR) + "/scenes/baffle_laminar.json") +
        " --preview --set time.end=0.04 --set render.width=320 --set render.height=180 --no-render --threads 1 --out " +
        quote(run.string()));
    EXPECT_EQ(r.status, 0) << r.output;
    return run;
  }
  // python3 with the stand-in paraview package first on the path, no bytecode in the source tree
  shell::Result python(const std::string& args) {
    return shell::run("PYTHONDONTWRITEBYTECODE=1 PYTHONPATH=" +
                      quote((fs::path(SLOSH_SOURCE_DIR) / "tests" / "app" / "paraview_stub").string()) +
                      " PARAVIEW_STUB_LOG=" + quote((dir_ / "calls.jsonl").string()) + " python3 " +
                      quote(kScript.string()) + " " + args);
  }
  fs::path dir_;
};

}  // namespace

TEST_F(ParaviewScript, Compiles) {
  const shell::Result r = shell::run("python3 -c " + quote("import py_compile, sys; py_compile.compile(sys.argv[1], cfile=sys.argv[2], doraise=True)") +
                                     " " + quote(kScript.string()) + " " + quote((dir_ / "script.pyc").string()));
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(ParaviewScript, TheArraysItReadsAreInTheSnapshots) {
  const std::string script = read(kScript);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(script, m, std::regex(R"(ARRAYS = \(([^)]*)\))")));
  const std::string list = m[1];
  std::vector<std::string> names;
  const std::regex quoted(R"x("([a-z_]+)")x");
  for (std::sregex_iterator it(list.begin(), list.end(), quoted), end; it != end; ++it)
    names.push_back((*it)[1]);
  ASSERT_GE(names.size(), 4u);
  const fs::path run = make_run();
  const std::string vtp = read(run / "snapshots" / "particles_000001.vtp");
  const std::string header = vtp.substr(0, vtp.find("<AppendedData"));
  for (const std::string& name : names)
    EXPECT_NE(header.find("Name=\"" + name + "\""), std::string::npos) << name;
  // and what the lab frame needs: the roll and its pivot
  EXPECT_NE(header.find("Name=\"RollDeg\""), std::string::npos);
  EXPECT_NE(header.find("Name=\"Pivot\""), std::string::npos);
}

TEST_F(ParaviewScript, BuildsTheFramesPipelineFromARunDirectory) {
  const fs::path run = make_run();
  const fs::path png = dir_ / "view.png";
  const shell::Result r = python(quote(run.string()) + " --time 0.02 --screenshot " + quote(png.string()));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string calls = read(dir_ / "calls.jsonl");
  EXPECT_NE(calls.find("\"call\": \"PVDReader\""), std::string::npos) << calls;
  EXPECT_NE(calls.find((run / "snapshots" / "particles.pvd").string()), std::string::npos);
  // the lab frame from position_lab, the particles split by kind, coloured as the frames
  EXPECT_NE(calls.find("\"property\": \"Function\", \"value\": \"position_lab\""), std::string::npos) << calls;
  EXPECT_NE(calls.find("\"property\": \"CoordinateResults\", \"value\": 1"), std::string::npos);
  EXPECT_NE(calls.find("[\"POINTS\", \"kind\"]"), std::string::npos);
  EXPECT_NE(calls.find("[\"POINTS\", \"pressure\"]"), std::string::npos);
  EXPECT_NE(calls.find("[\"POINTS\", \"stress\"]"), std::string::npos);
  EXPECT_NE(calls.find("\"call\": \"SaveScreenshot\""), std::string::npos);
  EXPECT_NE(calls.find(png.string()), std::string::npos);
  EXPECT_NE(calls.find("\"ImageResolution\": [320, 180]"), std::string::npos) << calls;  // run.json's size
  // the colour maps span run.json's ranges: viridis from 0 to 1500 Pa, YlOrRd to 100 kPa
  EXPECT_NE(calls.find("\"property\": \"RGBPoints\", \"value\": [0.0, 0.267004"), std::string::npos);
  EXPECT_NE(calls.find("100000.0, 0.50196"), std::string::npos) << calls;

  // the tank frame: the stored points, no calculator
  fs::remove(dir_ / "calls.jsonl");
  ASSERT_EQ(python(quote(run.string()) + " --frame tank --screenshot " + quote(png.string())).status, 0);
  EXPECT_EQ(read(dir_ / "calls.jsonl").find("position_lab"), std::string::npos);
}

TEST_F(ParaviewScript, BadArgumentsExitTwo) {
  EXPECT_EQ(python("").status, 2);
  EXPECT_EQ(python(quote((dir_ / "missing").string())).status, 2);
  EXPECT_EQ(python(quote(dir_.string()) + " --frame sideways").status, 2);
  EXPECT_EQ(python("--help").status, 0);
}
