// The scene loader: defaults, extends, --set, and error messages that name the file and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "app/scene_loader.h"

namespace fs = std::filesystem;
using nlohmann::json;
using slosh::app::load_scene;
using slosh::app::SceneError;

namespace {

// A fresh directory per test, so scene files of different tests never meet.
class Loader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("slosh_loader_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const json& doc) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << doc.dump(2);
    return p.string();
  }

  static json minimal() {
    return json::parse(R"({
      "time": {"end": 1.5},
      "tank": {"width": 0.6, "height": 0.3},
      "fluid": {"density": 1000, "viscosity": 1e-6,
                "blocks": [{"min": [0, 0], "max": [0.6, 0.1]}]}
    })");
  }

  // The message of the SceneError thrown by loading `file` with `sets`.
  static std::string error_of(const std::string& file, const std::vector<std::string>& sets = {}) {
    try {
      load_scene(file, sets);
    } catch (const SceneError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no SceneError for " << file;
    return {};
  }

  fs::path dir_;
};

}  // namespace

TEST_F(Loader, DefaultsFilledAndConsistentWithSceneDesc) {
  const std::string file = write("mini.json", minimal());
  const auto scene = load_scene(file);
  const json& r = scene.resolved;
  EXPECT_EQ(r["name"], "mini");
  EXPECT_FALSE(r.contains("extends"));
  EXPECT_DOUBLE_EQ(r["gravity"].get<double>(), 9.81);
  EXPECT_DOUBLE_EQ(r["resolution"]["l0"].get<double>(), 0.004);
  EXPECT_DOUBLE_EQ(r["resolution"]["re_factor"].get<double>(), 2.1);
  EXPECT_DOUBLE_EQ(r["resolution"]["beta"].get<double>(), 0.97);
  EXPECT_TRUE(r["time"]["fixed_dt"].is_null());
  EXPECT_DOUBLE_EQ(r["time"]["courant"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(r["time"]["dt_max"].get<double>(), 1e-3);
  EXPECT_TRUE(r["tank"]["motion"].is_null());
  EXPECT_TRUE(r["fluid"]["surface_wave"].is_null());
  EXPECT_EQ(r["walls"], json::array());
  EXPECT_EQ(r["solids"], json::array());
  EXPECT_EQ(r["turbulence"]["model"], "laminar");
  EXPECT_DOUBLE_EQ(r["turbulence"]["cs"].get<double>(), 0.12);
  EXPECT_DOUBLE_EQ(r["turbulence"]["filter_width"].get<double>(), 1.0);
  EXPECT_EQ(r["pressure"]["source"], "density");
  EXPECT_DOUBLE_EQ(r["pressure"]["gamma"].get<double>(), 0.01);
  EXPECT_EQ(r["pressure"]["solver"], "auto");
  EXPECT_DOUBLE_EQ(r["pressure"]["cg_tolerance"].get<double>(), 1e-8);
  EXPECT_DOUBLE_EQ(r["collision"]["distance"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(r["collision"]["restitution"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(r["output"]["probe_interval"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(r["output"]["snapshot_interval"].get<double>(), 1.0 / 30.0);
  EXPECT_DOUBLE_EQ(r["probes"]["pressure_sensor_y"].get<double>(), 0.015);
  EXPECT_DOUBLE_EQ(r["probes"]["pressure_sensor_size"].get<double>(), 0.006);
  EXPECT_EQ(r["probes"]["front"], false);
  EXPECT_EQ(r["render"]["field"], "pressure");
  EXPECT_EQ(r["render"]["frame"], "lab");
  EXPECT_EQ(r["render"]["width"], 1280);
  EXPECT_EQ(r["render"]["height"], 720);
  EXPECT_EQ(r["render"]["fps"], 30);
  EXPECT_EQ(r["render"]["pressure_range"], json::array({0.0, 1500.0}));
  EXPECT_EQ(r["render"]["stress_range"], json::array({0.0, 1e5}));
  EXPECT_EQ(r["render"]["speed_range"], json::array({0.0, 0.5}));

  // the SceneDesc the solver gets: the given values, SceneDesc's defaults elsewhere
  const slosh::SceneDesc& d = scene.desc;
  const slosh::SceneDesc def{};
  EXPECT_EQ(d.name, "mini");
  EXPECT_DOUBLE_EQ(d.t_end, 1.5);
  EXPECT_DOUBLE_EQ(d.tank_width, 0.6);
  EXPECT_DOUBLE_EQ(d.density, 1000);
  EXPECT_DOUBLE_EQ(d.viscosity, 1e-6);
  ASSERT_EQ(d.fluid_blocks.size(), 1u);
  EXPECT_DOUBLE_EQ(d.fluid_blocks[0].max.x(), 0.6);
  EXPECT_DOUBLE_EQ(d.fluid_blocks[0].max.y(), 0.1);
  EXPECT_FALSE(d.tank_moving);
  EXPECT_FALSE(d.fixed_dt.has_value());
  EXPECT_FALSE(d.pressure_relaxation_time.has_value());
  EXPECT_EQ(d.gravity, def.gravity);
  EXPECT_EQ(d.l0, def.l0);
  EXPECT_EQ(d.re_factor, def.re_factor);
  EXPECT_EQ(d.re_laplacian_factor, def.re_laplacian_factor);
  EXPECT_EQ(d.beta, def.beta);
  EXPECT_EQ(d.courant, def.courant);
  EXPECT_EQ(d.dt_max, def.dt_max);
  EXPECT_EQ(d.turbulence, def.turbulence);
  EXPECT_EQ(d.smagorinsky_cs, def.smagorinsky_cs);
  EXPECT_EQ(d.filter_width_factor, def.filter_width_factor);
  EXPECT_EQ(d.pressure_source, def.pressure_source);
  EXPECT_EQ(d.pressure_gamma, def.pressure_gamma);
  EXPECT_EQ(d.pressure_relaxation, def.pressure_relaxation);
  EXPECT_EQ(d.gradient_correction, def.gradient_correction);
  EXPECT_EQ(d.pressure_solver, def.pressure_solver);
  EXPECT_EQ(d.cg_tolerance, def.cg_tolerance);
  EXPECT_EQ(d.collision_distance, def.collision_distance);
  EXPECT_EQ(d.collision_restitution, def.collision_restitution);
  EXPECT_EQ(d.probe_interval, def.probe_interval);
  EXPECT_EQ(d.snapshot_interval, def.snapshot_interval);
  EXPECT_EQ(d.pressure_sensor_y, def.pressure_sensor_y);
  EXPECT_EQ(d.pressure_sensor_size, def.pressure_sensor_size);
  EXPECT_EQ(d.dam_break_front, def.dam_break_front);
  EXPECT_EQ(d.surface_wave_amplitude, 0.0);
}

TEST_F(Loader, SolidDefaultsAndFields) {
  json doc = minimal();
  doc["solids"] = json::parse(R"([{"min": [0.3, 0], "max": [0.304, 0.05], "clamp": ["bottom"]},
    {"min": [0, 0], "max": [0.004, 0.05], "youngs_modulus": 5e5, "break_strain": 0.05,
     "clamp": ["bottom", "left"], "spacing_ratio": 0.25}])");
  const auto d = load_scene(write("solid.json", doc)).desc;
  ASSERT_EQ(d.solids.size(), 2u);
  const slosh::SolidDesc def{};
  EXPECT_EQ(d.solids[0].density, def.density);
  EXPECT_EQ(d.solids[0].youngs_modulus, def.youngs_modulus);
  EXPECT_EQ(d.solids[0].poisson_ratio, def.poisson_ratio);
  EXPECT_EQ(d.solids[0].spacing_ratio, def.spacing_ratio);
  EXPECT_FALSE(d.solids[0].break_strain.has_value());
  EXPECT_EQ(d.solids[0].clamp, std::vector<slosh::Side>{slosh::Side::Bottom});
  EXPECT_DOUBLE_EQ(d.solids[0].rect.max.y(), 0.05);
  EXPECT_EQ(d.solids[1].youngs_modulus, 5e5);
  ASSERT_TRUE(d.solids[1].break_strain.has_value());
  EXPECT_EQ(*d.solids[1].break_strain, 0.05);
  EXPECT_EQ(d.solids[1].clamp, (std::vector<slosh::Side>{slosh::Side::Bottom, slosh::Side::Left}));
  EXPECT_EQ(d.solids[1].spacing_ratio, 0.25);
}

TEST_F(Loader, MotionWaveAndEnums) {
  json doc = minimal();
  doc["tank"]["motion"] = {{"amplitude_deg", 3}, {"period", 1.2}};
  doc["fluid"]["surface_wave"] = {{"amplitude", 0.002}, {"mode", 2}, {"start", "velocity"}};
  doc["time"]["fixed_dt"] = 3e-5;
  doc["turbulence"] = {{"model", "smagorinsky"}, {"cs", 0.15}};
  doc["pressure"] = {{"source", "mixed"}, {"solver", "cg"}, {"relaxation_time", 0.004}};
  const auto d = load_scene(write("m.json", doc)).desc;
  EXPECT_TRUE(d.tank_moving);
  EXPECT_EQ(d.roll_amplitude_deg, 3);
  EXPECT_EQ(d.roll_period, 1.2);
  EXPECT_EQ(d.surface_wave_amplitude, 0.002);
  EXPECT_EQ(d.surface_wave_mode, 2);
  EXPECT_EQ(d.surface_wave_start, slosh::SurfaceWaveStart::Velocity);
  ASSERT_TRUE(d.fixed_dt.has_value());
  EXPECT_EQ(*d.fixed_dt, 3e-5);
  EXPECT_EQ(d.turbulence, slosh::TurbulenceModel::Smagorinsky);
  EXPECT_EQ(d.smagorinsky_cs, 0.15);
  EXPECT_EQ(d.pressure_source, slosh::PressureSource::Mixed);
  EXPECT_EQ(d.pressure_solver, slosh::PressureSolverKind::Cg);
  ASSERT_TRUE(d.pressure_relaxation_time.has_value());
  EXPECT_EQ(*d.pressure_relaxation_time, 0.004);
  for (const auto& [name, kind] : {std::pair{"amg", slosh::PressureSolverKind::Amg},
                                   {"cholmod", slosh::PressureSolverKind::Cholmod}}) {
    doc["pressure"] = {{"solver", name}};
    EXPECT_EQ(load_scene(write("s.json", doc)).desc.pressure_solver, kind) << name;
  }
}

TEST_F(Loader, ExtendsChainOverridesRecursivelyAndReplacesLists) {
  json base = minimal();
  base["name"] = "the_base";
  base["tank"]["motion"] = {{"amplitude_deg", 4}, {"period", 1.4}};
  base["fluid"]["blocks"].push_back({{"min", {0, 0.2}}, {"max", {0.1, 0.25}}});
  base["resolution"] = {{"l0", 0.004}, {"beta", 0.95}};
  write("base.json", base);
  write("mid.json", json::parse(R"({"extends": "base.json", "tank": {"motion": {"period": 1.2}},
                                   "resolution": {"l0": 0.002}})"));
  const std::string leaf = write("sub/leaf.json", json::parse(R"({"extends": "../mid.json",
      "fluid": {"blocks": [{"min": [0, 0], "max": [0.3, 0.05]}]}, "time": {"end": 0.5}})"));
  const auto scene = load_scene(leaf);
  const json& r = scene.resolved;
  EXPECT_EQ(r["name"], "leaf");  // names are not inherited
  EXPECT_FALSE(r.contains("extends"));
  EXPECT_DOUBLE_EQ(r["tank"]["motion"]["period"].get<double>(), 1.2);       // mid
  EXPECT_DOUBLE_EQ(r["tank"]["motion"]["amplitude_deg"].get<double>(), 4);  // base
  EXPECT_DOUBLE_EQ(r["resolution"]["l0"].get<double>(), 0.002);             // mid
  EXPECT_DOUBLE_EQ(r["resolution"]["beta"].get<double>(), 0.95);            // base
  EXPECT_DOUBLE_EQ(r["time"]["end"].get<double>(), 0.5);                    // leaf
  EXPECT_DOUBLE_EQ(r["fluid"]["density"].get<double>(), 1000);              // base
  ASSERT_EQ(r["fluid"]["blocks"].size(), 1u);  // the leaf's list replaces the base's whole
  EXPECT_DOUBLE_EQ(r["fluid"]["blocks"][0]["max"][0].get<double>(), 0.3);

  // null in a child switches a base object off
  const std::string still =
      write("still.json", json::parse(R"({"extends": "base.json", "tank": {"motion": null}})"));
  EXPECT_FALSE(load_scene(still).desc.tank_moving);
}

TEST_F(Loader, ExtendsCycleDetected) {
  write("a.json", json::parse(R"({"extends": "b.json", "time": {"end": 1}})"));
  write("b.json", json::parse(R"({"extends": "c.json"})"));
  write("c.json", json::parse(R"({"extends": "a.json"})"));
  const std::string msg = error_of((dir_ / "a.json").string());
  EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"extends\""), std::string::npos) << msg;

  write("self.json", json::parse(R"({"extends": "self.json"})"));
  EXPECT_NE(error_of((dir_ / "self.json").string()).find("cycle"), std::string::npos);
}

TEST_F(Loader, ExtendsMissingBaseNamesTheBase) {
  const std::string f = write("child.json", json::parse(R"({"extends": "nowhere.json"})"));
  const std::string msg = error_of(f);
  EXPECT_NE(msg.find("nowhere.json"), std::string::npos) << msg;
}

TEST_F(Loader, UnknownKeyNamesFileAndKey) {
  json doc = minimal();
  doc["tank"]["motoin"] = nullptr;
  const std::string f = write("unknown.json", doc);
  const std::string msg = error_of(f);
  EXPECT_EQ(msg.rfind(f + ": key \"tank.motoin\": unknown key", 0), 0u) << msg;

  json top = minimal();
  top["gravty"] = 9.8;
  const std::string f2 = write("unknown_top.json", top);
  EXPECT_EQ(error_of(f2).rfind(f2 + ": key \"gravty\": unknown key", 0), 0u) << error_of(f2);

  json item = minimal();
  item["solids"] = json::parse(R"([{"min": [0.3, 0], "max": [0.31, 0.05], "youngs": 1e6}])");
  const std::string f3 = write("unknown_item.json", item);
  EXPECT_NE(error_of(f3).find(f3 + ": key \"solids.0.youngs\": unknown key"), std::string::npos)
      << error_of(f3);
}

TEST_F(Loader, WrongTypeNamesFileAndKey) {
  struct Case {
    const char* ptr;
    json value;
    const char* key;
  };
  const std::vector<Case> cases = {
      {"/time/end", "ten", "time.end"},
      {"/probes/front", 1, "probes.front"},
      {"/turbulence/model", "les", "turbulence.model"},
      {"/fluid/blocks", json::object(), "fluid.blocks"},
      {"/fluid/blocks/0/min", json::array({0}), "fluid.blocks.0.min"},
      {"/render/width", 1280.5, "render.width"},
      {"/render/width", 8, "render.width"},
      {"/render/pressure_range", json::array({10, 0}), "render.pressure_range"},
      {"/tank", 3, "tank"},
      {"/resolution/l0", nullptr, "resolution.l0"},
  };
  for (const Case& c : cases) {
    json doc = minimal();
    doc[json::json_pointer(c.ptr)] = c.value;
    const std::string f = write("wrong.json", doc);
    const std::string msg = error_of(f);
    EXPECT_EQ(msg.rfind(f + ": key \"" + c.key + "\": expected ", 0), 0u) << msg;
    EXPECT_NE(msg.find("got " + c.value.dump()), std::string::npos) << msg;
  }
}

TEST_F(Loader, OutOfRangeNamesFileAndKey) {
  json doc = minimal();
  doc["solids"] = json::parse(R"([{"min": [0.3, 0], "max": [0.304, 0.05], "poisson_ratio": 0.7}])");
  const std::string f = write("x.json", doc);
  EXPECT_EQ(error_of(f),
            f + ": key \"solids.0.poisson_ratio\": expected a number in [0, 0.5), got 0.7");

  const std::vector<std::pair<const char*, json>> cases = {
      {"/resolution/l0", 0},           {"/fluid/density", -1},    {"/time/end", 0},
      {"/resolution/beta", 1.2},       {"/time/fixed_dt", -1e-5}, {"/output/probe_interval", 0},
      {"/turbulence/filter_width", 0}, {"/render/fps", 0},
  };
  for (const auto& [ptr, value] : cases) {
    json d = minimal();
    d[json::json_pointer(ptr)] = value;
    const std::string file = write("range.json", d);
    std::string key = std::string(ptr).substr(1);
    std::replace(key.begin(), key.end(), '/', '.');
    EXPECT_EQ(error_of(file).rfind(file + ": key \"" + key + "\": expected a", 0), 0u)
        << error_of(file);
  }
  json bs = minimal();
  bs["solids"] = json::parse(R"([{"min": [0.3, 0], "max": [0.304, 0.05], "break_strain": 0}])");
  const std::string fb = write("bs.json", bs);
  EXPECT_NE(error_of(fb).find("key \"solids.0.break_strain\": expected a number > 0 or null"),
            std::string::npos)
      << error_of(fb);
}

TEST_F(Loader, RequiredKeyMissing) {
  json doc = minimal();
  doc["time"].erase("end");
  const std::string f = write("req.json", doc);
  EXPECT_EQ(error_of(f).rfind(f + ": key \"time.end\": required", 0), 0u) << error_of(f);
}

TEST_F(Loader, ImpossibleGeometryNamesFileAndKey) {
  auto check = [&](const json& doc, const std::string& key) {
    const std::string f = write("geo.json", doc);
    const std::string msg = error_of(f);
    EXPECT_EQ(msg.rfind(f + ": key \"" + key + "\": expected ", 0), 0u) << msg;
  };
  json outside = minimal();
  outside["fluid"]["blocks"][0]["max"] = {0.7, 0.1};
  check(outside, "fluid.blocks.0.max");
  json inverted = minimal();
  inverted["fluid"]["blocks"][0]["max"] = {0.6, 0.0};
  check(inverted, "fluid.blocks.0.max");
  json wall = minimal();
  wall["walls"] = json::parse(R"([{"min": [-0.1, 0], "max": [0.05, 0.05]}])");
  check(wall, "walls.0.min");
  json solid = minimal();
  solid["solids"] = json::parse(R"([{"min": [0.3, 0], "max": [0.3, 0.05]}])");
  check(solid, "solids.0.max");
  json sensor = minimal();
  sensor["probes"] = {{"pressure_sensor_y", 0.5}};
  check(sensor, "probes.pressure_sensor_y");
  json face = minimal();  // a 10 mm face centred 4 mm above the floor reaches below it
  face["probes"] = {{"pressure_sensor_y", 0.004}, {"pressure_sensor_size", 0.01}};
  check(face, "probes.pressure_sensor_size");
  face["probes"]["pressure_sensor_size"] = -0.001;
  check(face, "probes.pressure_sensor_size");
  json wave = minimal();
  wave["fluid"]["surface_wave"] = {{"amplitude", 0.2}};
  check(wave, "fluid.surface_wave.amplitude");
  // a solid overlapping nothing is fine
  json lone = minimal();
  lone["solids"] = json::parse(R"([{"min": [0.3, 0.2], "max": [0.304, 0.25]}])");
  EXPECT_NO_THROW(load_scene(write("lone.json", lone)));
}

TEST_F(Loader, ErrorInBaseNamesTheBaseFile) {
  json base = minimal();
  base["fluid"]["viscosity"] = -1;
  const std::string b = write("bad_base.json", base);
  const std::string c = write("child.json", json::parse(R"({"extends": "bad_base.json"})"));
  const std::string msg = error_of(c);
  EXPECT_EQ(msg.rfind(fs::path(b).lexically_normal().string() + ": key \"fluid.viscosity\"", 0), 0u)
      << msg;
}

TEST_F(Loader, InvalidJsonNamesTheFile) {
  const fs::path p = dir_ / "broken.json";
  std::ofstream(p) << "{\"time\": {\"end\": 1,}";
  const std::string msg = error_of(p.string());
  EXPECT_EQ(msg.rfind(p.string() + ": invalid JSON", 0), 0u) << msg;
}

TEST_F(Loader, SetOverridesNestedKeysListItemsNullAndLists) {
  json doc = minimal();
  doc["tank"]["motion"] = {{"amplitude_deg", 4}, {"period", 1.4}};
  doc["solids"] = json::parse(R"([{"min": [0.3, 0], "max": [0.304, 0.05], "clamp": ["bottom"]}])");
  const std::string f = write("set.json", doc);

  auto s = load_scene(
      f, {"time.end=2", "solids.0.youngs_modulus=5e5", "turbulence.model=smagorinsky",
          "render.pressure_range=[0,2000]", "solids.0.break_strain=0.05", "name=renamed"});
  EXPECT_EQ(s.desc.t_end, 2);
  EXPECT_EQ(s.desc.solids.at(0).youngs_modulus, 5e5);
  EXPECT_EQ(s.desc.turbulence, slosh::TurbulenceModel::Smagorinsky);
  EXPECT_EQ(s.resolved["render"]["pressure_range"], json::array({0.0, 2000.0}));
  EXPECT_EQ(*s.desc.solids.at(0).break_strain, 0.05);
  EXPECT_EQ(s.desc.name, "renamed");
  EXPECT_EQ(s.resolved["time"]["end"], 2.0);

  s = load_scene(f, {"tank.motion=null", "solids=[]"});
  EXPECT_FALSE(s.desc.tank_moving);
  EXPECT_TRUE(s.desc.solids.empty());
  EXPECT_TRUE(s.resolved["tank"]["motion"].is_null());

  // an object value, then a key inside it; setting a key under null creates the object
  s = load_scene(f, {"tank.motion=null", "tank.motion.period=2"});
  EXPECT_TRUE(s.desc.tank_moving);
  EXPECT_EQ(s.desc.roll_period, 2);
  EXPECT_EQ(s.desc.roll_amplitude_deg, slosh::SceneDesc{}.roll_amplitude_deg);
  s = load_scene(f,
                 {R"(fluid.surface_wave={"amplitude": 0.001, "mode": 2})", "solids.0.min.0=0.29"});
  EXPECT_EQ(s.desc.surface_wave_mode, 2);
  EXPECT_DOUBLE_EQ(s.desc.solids.at(0).rect.min.x(), 0.29);

  // a list item appended at index == size
  s = load_scene(f, {R"(walls.0={"min": [0.1, 0], "max": [0.12, 0.02]})"});
  EXPECT_EQ(s.desc.walls.size(), 1u);
}

TEST_F(Loader, SetRejectsUnknownPathsAndBadValues) {
  json doc = minimal();
  doc["solids"] = json::parse(R"([{"min": [0.3, 0], "max": [0.304, 0.05]}])");
  const std::string f = write("set.json", doc);
  auto msg = error_of(f, {"tank.motoin.period=1"});
  EXPECT_EQ(msg.rfind(f + " (--set): key \"tank.motoin.period\": unknown key", 0), 0u) << msg;
  msg = error_of(f, {"solids.0.young=1"});
  EXPECT_NE(msg.find("key \"solids.0.young\": unknown key"), std::string::npos) << msg;
  msg = error_of(f, {"tank.0=1"});
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  msg = error_of(f, {"extends=other.json"});
  EXPECT_NE(msg.find("key \"extends\""), std::string::npos) << msg;
  msg = error_of(f, {"solids.3.density=1"});
  EXPECT_NE(msg.find("key \"solids.3.density\": index 3 out of range"), std::string::npos) << msg;
  msg = error_of(f, {"time.end"});
  EXPECT_NE(msg.find("KEY=VALUE"), std::string::npos) << msg;
  // the value is checked like a file's, and the message says it came from --set
  msg = error_of(f, {"solids.0.poisson_ratio=0.7"});
  EXPECT_EQ(msg, f + " (--set): key \"solids.0.poisson_ratio\": expected a number in [0, 0.5), "
                     "got 0.7");
  msg = error_of(f, {"time.end=soon"});
  EXPECT_EQ(msg.rfind(f + " (--set): key \"time.end\": expected a number > 0, got \"soon\"", 0), 0u)
      << msg;
}

TEST(SceneFiles, EverySceneLoads) {
  const fs::path scenes = fs::path(SLOSH_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scenes)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    EXPECT_NO_THROW({
      try {
        const auto s = load_scene(entry.path().string());
        EXPECT_EQ(s.desc.name, entry.path().stem().string());
      } catch (const SceneError& e) {
        ADD_FAILURE() << e.what();
        throw;
      }
    }) << entry.path();
  }
  EXPECT_GE(count, 4);
}

TEST(SceneFiles, PaperScenesCarryThePaperValues) {
  const fs::path scenes = fs::path(SLOSH_SOURCE_DIR) / "scenes";
  const auto base = load_scene((scenes / "base_tank.json").string()).desc;
  EXPECT_EQ(base.tank_width, 0.609);
  EXPECT_EQ(base.tank_height, 0.345);
  EXPECT_EQ(base.density, 917.0);
  EXPECT_EQ(base.viscosity, 5.0e-5);
  EXPECT_EQ(base.l0, 0.004);
  EXPECT_TRUE(base.tank_moving);
  EXPECT_EQ(base.roll_amplitude_deg, 4.0);
  EXPECT_EQ(base.roll_period, 1.4);
  ASSERT_EQ(base.fluid_blocks.size(), 1u);
  EXPECT_EQ(base.fluid_blocks[0].max.y(), 0.115);
  const auto still = load_scene((scenes / "hydrostatic.json").string()).desc;
  EXPECT_FALSE(still.tank_moving);
  EXPECT_EQ(still.t_end, 2.0);
  const auto dam = load_scene((scenes / "dam_break.json").string()).desc;
  EXPECT_TRUE(dam.dam_break_front);
  EXPECT_EQ(dam.fluid_blocks.at(0).max.x(), 0.146);
  EXPECT_EQ(dam.fluid_blocks.at(0).max.y(), 0.292);
  EXPECT_EQ(dam.tank_width, 0.584);
}

// The paper's comparisons (docs/DESIGN.md section 3) as scene pairs that differ only in what they
// compare: every resolved key outside `allowed` (dotted prefixes) is the same in both.
std::set<std::string> differing_keys(const std::string& a, const std::string& b) {
  const fs::path scenes = fs::path(SLOSH_SOURCE_DIR) / "scenes";
  const json fa = load_scene((scenes / a).string()).resolved.flatten();
  const json fb = load_scene((scenes / b).string()).resolved.flatten();
  std::set<std::string> keys;
  for (const auto& [k, v] : fa.items())
    if (!fb.contains(k) || fb[k] != v) keys.insert(k);
  for (const auto& [k, v] : fb.items())
    if (!fa.contains(k)) keys.insert(k);
  keys.erase("/name");
  keys.erase("/description");
  return keys;
}

void expect_only_under(const std::set<std::string>& keys, const std::vector<std::string>& allowed,
                       const std::string& pair) {
  EXPECT_FALSE(keys.empty()) << pair << " do not differ at all";
  for (const auto& k : keys) {
    bool ok = false;
    for (const auto& prefix : allowed) ok = ok || k.rfind(prefix, 0) == 0;
    EXPECT_TRUE(ok) << pair << " also differ in " << k;
  }
}

TEST(SceneFiles, ComparisonsDifferOnlyInWhatTheyCompare) {
  expect_only_under(differing_keys("baffle_laminar.json", "baffle_les.json"),
                    {"/turbulence/", "/render/"}, "laminar vs LES");
  expect_only_under(differing_keys("baffle_les.json", "baffle_les_original_ppe.json"),
                    {"/pressure/source", "/pressure/relaxation"}, "improved vs original PPE");
  expect_only_under(differing_keys("no_baffle.json", "baffle_laminar.json"), {"/solids"},
                    "without vs with the baffle");
  expect_only_under(differing_keys("baffle_les.json", "baffle_damage.json"),
                    {"/solids/0/youngs_modulus", "/solids/0/break_strain", "/render/"},
                    "intact vs breaking baffle");
}

TEST(SceneFiles, ReadmeDocumentsEverySchemaKey) {
  std::ifstream in(fs::path(SLOSH_SOURCE_DIR) / "scenes" / "README.md");
  ASSERT_TRUE(in) << "scenes/README.md missing";
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string readme = buf.str();
  for (const auto& spec : slosh::app::scene_schema())
    EXPECT_NE(readme.find("`" + spec.key + "`"), std::string::npos)
        << "scenes/README.md does not document `" << spec.key << "`";
  // the table carries the schema's own defaults and ranges
  EXPECT_NE(readme.find(slosh::app::schema_markdown()), std::string::npos)
      << "the key table of scenes/README.md is stale: run scripts/update-scene-readme.sh";
}

TEST(Schema, KeysNormaliseAndEveryParentExists) {
  EXPECT_EQ(slosh::app::schema_key_of("solids.0.youngs_modulus"), "solids[].youngs_modulus");
  EXPECT_EQ(slosh::app::schema_key_of("fluid.blocks.12.min.0"), "fluid.blocks[].min[]");
  std::set<std::string> seen;
  for (const auto& spec : slosh::app::scene_schema()) {
    EXPECT_TRUE(seen.insert(spec.key).second) << "duplicate " << spec.key;
    const auto dot = spec.key.rfind('.');
    if (dot != std::string::npos) {
      EXPECT_TRUE(seen.count(spec.key.substr(0, dot))) << spec.key << " before its parent";
    }
    EXPECT_FALSE(spec.doc.empty()) << spec.key;
  }
}
