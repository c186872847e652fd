#include "app/scene_loader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace slosh::app {

namespace fs = std::filesystem;
using nlohmann::json;

SceneError::SceneError(std::string file, std::string key, const std::string& message)
    : std::runtime_error(file + ": " + (key.empty() ? std::string() : "key \"" + key + "\": ") +
                         message),
      file_(std::move(file)),
      key_(std::move(key)) {}

const char* pressure_solver_name(PressureSolverKind kind) {
  switch (kind) {
    case PressureSolverKind::Amg:
      return "amg";
    case PressureSolverKind::Cg:
      return "cg";
    case PressureSolverKind::Mic:
      return "mic";
    case PressureSolverKind::Cholmod:
      return "cholmod";
    case PressureSolverKind::Auto:
      return "auto";
  }
  return "cholmod";
}

namespace {

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool valid_utf8(const std::string& s) {
  try {
    (void)json(s).dump();
    return true;
  } catch (const json::type_error&) {
    return false;
  }
}

std::string shorten(const json& v) {
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

Bound gt(double v) {
  return {v, false};
}
Bound ge(double v) {
  return {v, true};
}
Bound lt(double v) {
  return {v, false};
}
Bound le(double v) {
  return {v, true};
}

// The one table of scene keys. Defaults are taken from SceneDesc / SolidDesc so the two cannot
// drift apart; required keys (no sensible default) have none.
std::vector<KeySpec> make_schema() {
  const SceneDesc d{};
  const SolidDesc sd{};
  std::vector<KeySpec> s;
  auto add = [&s](std::string key, KeyType type, json def, std::string unit,
                  std::string doc) -> KeySpec& {
    KeySpec k;
    k.key = std::move(key);
    k.type = type;
    k.default_value = std::move(def);
    k.unit = std::move(unit);
    k.doc = std::move(doc);
    s.push_back(std::move(k));
    return s.back();
  };
  auto required = [&](std::string key, KeyType type, std::string unit,
                      std::string doc) -> KeySpec& {
    KeySpec& k = add(std::move(key), type, nullptr, std::move(unit), std::move(doc));
    k.required = true;
    return k;
  };
  auto rect = [&](const std::string& key, const std::string& what) {
    add(key, KeyType::List, json::array(), "",
        "rectangles of " + what + ", each {\"min\": [x, y], \"max\": [x, y]}");
    add(key + "[]", KeyType::Section, json::object(), "", "one rectangle of " + what);
    required(key + "[].min", KeyType::Point, "m", "lower-left corner [x, y]");
    required(key + "[].max", KeyType::Point, "m",
             "upper-right corner [x, y], above and right of min");
  };

  add("extends", KeyType::String, nullptr, "",
      "path of a base scene, relative to this file; this file's keys override the base's "
      "(objects merged key by key, lists replaced whole); chains allowed, cycles are an error")
      .nullable = true;
  add("name", KeyType::String, nullptr, "",
      "scene name: the default run directory is out/<name>; not inherited through extends");
  add("description", KeyType::String, "", "", "free text: what the scene shows");
  {
    // without gravity nothing holds the free surface or fixes the hydrostatic pressure the
    // solver starts from
    KeySpec& k = add("gravity", KeyType::Number, d.gravity, "m/s^2",
                     "gravitational acceleration (a free surface needs some)");
    k.lo = gt(0);
    k.hi = le(1000);
  }

  add("resolution", KeyType::Section, json::object(), "", "particle resolution");
  add("resolution.l0", KeyType::Number, d.l0, "m", "fluid particle spacing").lo = gt(0);
  {
    KeySpec& k =
        add("resolution.re_factor", KeyType::Number, d.re_factor, "", "kernel radius re / l0");
    k.lo = gt(1);
    k.hi = le(5);
  }
  {
    KeySpec& k = add("resolution.re_laplacian_factor", KeyType::Number, d.re_laplacian_factor, "",
                     "kernel radius of the Laplacian / l0 (standard MPS uses a wider one)");
    k.lo = gt(1);
    k.hi = le(5);
  }
  {
    KeySpec& k =
        add("resolution.neighbour_skin", KeyType::Number, d.neighbour_skin, "",
            "Verlet skin of the neighbour lists / l0: a list is searched anew only when "
            "a particle has moved half of it; results do not depend on it, only the speed");
    k.lo = ge(0);
    k.hi = le(2);
  }
  {
    KeySpec& k = add("resolution.renumber_interval", KeyType::Integer, d.renumber_interval, "",
                     "steps between two renumberings of the fluid particles by neighbour cell "
                     "(0: never), which keeps a particle's neighbours at nearby indices; results "
                     "change only by round-off, the speed a lot once sloshing has mixed them");
    k.lo = ge(0);
    k.hi = le(1000000);
  }
  {
    KeySpec& k = add("resolution.beta", KeyType::Number, d.beta, "",
                     "free-surface threshold: a particle with n* < beta n0 is on the surface");
    k.lo = gt(0);
    k.hi = lt(1);
  }

  add("time", KeyType::Section, json::object(), "", "time stepping");
  required("time.end", KeyType::Number, "s", "simulated duration").lo = gt(0);
  {
    KeySpec& k = add("time.fixed_dt", KeyType::Number, nullptr, "s",
                     "fixed time step; null = adaptive (Courant number and dt_max)");
    k.nullable = true;
    k.lo = gt(0);
  }
  {
    KeySpec& k = add("time.courant", KeyType::Number, d.courant, "",
                     "adaptive step: dt <= courant * l0 / (max speed)");
    k.lo = gt(0);
    k.hi = le(1);
  }
  add("time.dt_max", KeyType::Number, d.dt_max, "s",
      "adaptive step: upper bound; scale it with l0 (at l0 = 2 mm 1e-3 s blows up within 0.02 s, "
      "5e-4 s runs)")
      .lo = gt(0);

  add("tank", KeyType::Section, json::object(), "", "the rectangular tank (inner size)");
  required("tank.width", KeyType::Number, "m", "inner width").lo = gt(0);
  required("tank.height", KeyType::Number, "m", "inner height").lo = gt(0);
  add("tank.motion", KeyType::Section, nullptr, "",
      "roll about the bottom mid-point, theta = amplitude sin(2 pi t / period) (Eq. 32); "
      "null = the tank stands still")
      .nullable = true;
  {
    KeySpec& k = add("tank.motion.amplitude_deg", KeyType::Number, d.roll_amplitude_deg, "deg",
                     "roll amplitude theta_max");
    k.lo = ge(0);
    k.hi = lt(90);
  }
  add("tank.motion.period", KeyType::Number, d.roll_period, "s", "roll period T").lo = gt(0);

  add("fluid", KeyType::Section, json::object(), "", "the liquid");
  {
    KeySpec& k = required("fluid.density", KeyType::Number, "kg/m^3", "density of a liquid");
    k.lo = ge(100);
    k.hi = le(25000);
  }
  {
    KeySpec& k = required("fluid.viscosity", KeyType::Number, "m^2/s", "kinematic viscosity");
    k.lo = ge(0);
    k.hi = le(1);
  }
  add("fluid.wall_slip", KeyType::Bool, d.wall_slip, "",
      "the walls in the viscous term: false = no-slip (wall particles at rest), true = free slip "
      "(wall particles left out of the Laplacian: no shear from the walls)");
  rect("fluid.blocks", "fluid");
  add("fluid.surface_wave", KeyType::Section, nullptr, "",
      "initial free surface y_top + amplitude cos(mode pi x / width), for free-decay tests; "
      "null = flat")
      .nullable = true;
  required("fluid.surface_wave.amplitude", KeyType::Number, "m",
           "wave amplitude at the walls (smaller than the fill depth)");
  add("fluid.surface_wave.mode", KeyType::Integer, d.surface_wave_mode, "",
      "sloshing mode number n (half wavelengths across the tank)");
  {
    KeySpec& k = s.back();
    k.lo = ge(1);
    k.hi = le(1000);
  }
  add("fluid.surface_wave.start", KeyType::String,
      d.surface_wave_start == SurfaceWaveStart::Velocity ? "velocity" : "shape", "",
      "\"shape\": the surface at its crest, at rest (on the lattice: whole rows, a step when the "
      "amplitude is under l0); \"velocity\": the surface flat, moving with the mode's linear "
      "velocity field as it passes its mean level")
      .choices = {"shape", "velocity"};

  rect("walls", "extra fixed wall particles");

  add("solids", KeyType::List, json::array(), "", "elastic bodies (the baffle)");
  add("solids[]", KeyType::Section, json::object(), "", "one elastic rectangle");
  required("solids[].min", KeyType::Point, "m", "lower-left corner [x, y]");
  required("solids[].max", KeyType::Point, "m", "upper-right corner [x, y]");
  {
    KeySpec& k = add("solids[].density", KeyType::Number, sd.density, "kg/m^3", "density");
    k.lo = ge(10);
    k.hi = le(25000);
  }
  {
    KeySpec& k = add("solids[].youngs_modulus", KeyType::Number, sd.youngs_modulus, "Pa",
                     "Young's modulus E");
    k.lo = gt(0);
    k.hi = le(1e12);
  }
  {
    KeySpec& k =
        add("solids[].poisson_ratio", KeyType::Number, sd.poisson_ratio, "", "Poisson ratio nu");
    k.lo = ge(0);
    k.hi = lt(0.5);
  }
  add("solids[].clamp", KeyType::List, json::array(), "",
      "sides held fixed to the tank, e.g. [\"bottom\"]");
  add("solids[].clamp[]", KeyType::String, nullptr, "", "a side of the rectangle").choices = {
      "bottom", "top", "left", "right"};
  {
    KeySpec& k = add("solids[].break_strain", KeyType::Number, nullptr, "",
                     "bond strain (l - l0)/l0 at which a bond breaks; null = unbreakable");
    k.nullable = true;
    k.lo = gt(0);
  }
  {
    KeySpec& k = add("solids[].spacing_ratio", KeyType::Number, sd.spacing_ratio, "",
                     "solid particle spacing / l0 (finer than the fluid's for bending)");
    k.lo = gt(0);
    k.hi = le(1);
  }
  add("solids[].damping", KeyType::Number, sd.damping, "1/s",
      "mass-proportional velocity damping of the solid (structural damping; the coupling needs "
      "none; 0 = none)")
      .lo = ge(0);
  add("solids[].integrator", KeyType::String,
      sd.integrator == SolidIntegrator::Implicit ? "implicit" : "explicit", "",
      "time integration over a fluid step: \"implicit\" (one generalized-alpha step, Newton) or "
      "\"explicit\" (symplectic-Euler sub-steps at the P-wave stability limit)")
      .choices = {"implicit", "explicit"};

  add("turbulence", KeyType::Section, json::object(), "", "sub-particle-scale turbulence (LES)");
  add("turbulence.model", KeyType::String,
      d.turbulence == TurbulenceModel::Smagorinsky ? "smagorinsky" : "laminar", "",
      "\"laminar\" (MPS-VL) or \"smagorinsky\" (LES, Eqs. 25-27)")
      .choices = {"laminar", "smagorinsky"};
  add("turbulence.cs", KeyType::Number, d.smagorinsky_cs, "", "Smagorinsky constant Cs").lo = ge(0);
  add("turbulence.filter_width", KeyType::Number, d.filter_width_factor, "l0",
      "filter width Delta / l0")
      .lo = gt(0);

  add("pressure", KeyType::Section, json::object(), "", "pressure Poisson equation");
  add("pressure.source", KeyType::String,
      d.pressure_source == PressureSource::Mixed ? "mixed" : "density", "",
      "PPE source: \"density\" (Eq. 8) or \"mixed\" (divergence + density, Eq. 34)")
      .choices = {"density", "mixed"};
  add("pressure.gamma", KeyType::Number, d.pressure_gamma, "",
      "Eq. 34 relaxation gamma; not used while pressure.relaxation_time is set")
      .lo = ge(0);
  {
    KeySpec& k = add("pressure.relaxation_time", KeyType::Number, nullptr, "s",
                     "Eq. 34 with gamma = min(1, dt / relaxation_time) in each step, so that the "
                     "density term does not depend on the step (the paper's gamma 0.01 at 4e-5 s "
                     "is 0.004 s); null = the fixed pressure.gamma");
    k.nullable = true;
    k.lo = gt(0);
  }
  {
    KeySpec& k =
        add("pressure.divergence_weight", KeyType::Number, d.pressure_divergence_weight, "",
            "Eq. 34's divergence term times this weight (1: Eq. 34 as printed); below 1 "
            "each step removes that share of the predicted velocity's divergence");
    k.lo = gt(0);
    k.hi = le(1);
  }
  {
    KeySpec& k = add("pressure.relaxation", KeyType::Number, d.pressure_relaxation, "",
                     "scale of the Eq. 8 density source (0.2 as in Koshizuka's sample code)");
    k.lo = gt(0);
    k.hi = le(1);
  }
  add("pressure.gradient_correction", KeyType::Bool, d.gradient_correction, "",
      "pressure gradient with the corrective matrix (false: the plain MPS gradient, Eq. 5)");
  add("pressure.surface_offset", KeyType::Number, d.surface_offset, "l0",
      "distance from the surface particles' centres out to the free surface, where p = 0; the "
      "surface particles take p = rho f.n times it (0: p = 0 on them, Eq. 11 as printed)")
      .lo = ge(0);
  add("pressure.solver", KeyType::String, pressure_solver_name(d.pressure_solver), "",
      "\"auto\" (mic below 10000 fluid, wall and dummy particles, amg from there: the faster "
      "of the two on either side), \"mic\" (CG preconditioned by modified incomplete Cholesky "
      "MIC(0), warm-started), \"amg\" "
      "(CG preconditioned by smoothed-aggregation multigrid, warm-started), \"cg\" (CG "
      "preconditioned by Eigen's incomplete Cholesky, warm-started) or \"cholmod\" (sparse "
      "Cholesky)")
      .choices = {"auto", "mic", "amg", "cg", "cholmod"};
  add("pressure.cg_tolerance", KeyType::Number, d.cg_tolerance, "",
      "mic, amg, cg: relative residual tolerance (looser than 1e-2 is no pressure solve; tighter "
      "than "
      "1e-14 "
      "is below round-off; 1e-8 moves the probes no more than round-off does, BENCHMARKS.md)");
  {
    KeySpec& k = s.back();
    k.lo = ge(1e-14);
    k.hi = lt(1e-2);
  }
  {
    KeySpec& k =
        add("pressure.preconditioner_interval", KeyType::Integer, d.preconditioner_interval, "",
            "mic, amg: matrices solved with one preconditioner (the MIC(0) factor, the AMG "
            "hierarchy) before it is built anew, those between taking it row by particle "
            "(1: built for each); the speed changes, the results only by the tolerance");
    k.lo = ge(1);
    k.hi = le(1000);
  }

  add("collision", KeyType::Section, json::object(), "", "collision correction (Eqs. 28-31)");
  {
    KeySpec& k = add("collision.distance", KeyType::Number, d.collision_distance, "l0",
                     "particles closer than distance * l0 are pushed apart; 0 = off");
    k.lo = ge(0);
    k.hi = le(1);
  }
  {
    KeySpec& k = add("collision.wall_distance", KeyType::Number, nullptr, "l0",
                     "a fluid particle closer than wall_distance * l0 to a wall or dummy "
                     "particle is pushed back; null = collision.distance");
    k.nullable = true;
    k.lo = ge(0);
    k.hi = le(1);
  }
  {
    KeySpec& k = add("collision.restitution", KeyType::Number, d.collision_restitution, "",
                     "restitution coefficient of the correction");
    k.lo = ge(0);
    k.hi = le(1);
  }

  add("output", KeyType::Section, json::object(), "", "what the run writes and how often");
  add("output.probe_interval", KeyType::Number, d.probe_interval, "s",
      "time between probes.csv rows")
      .lo = gt(0);
  add("output.snapshot_interval", KeyType::Number, d.snapshot_interval, "s",
      "time between particle snapshots (one video frame each)")
      .lo = gt(0);

  add("probes", KeyType::Section, json::object(), "", "numerical probes");
  add("probes.pressure_sensor_y", KeyType::Number, d.pressure_sensor_y, "m",
      "height of the right-wall pressure sensor (p_right) above the tank bottom: the centre of "
      "its face")
      .lo = ge(0);
  add("probes.pressure_sensor_size", KeyType::Number, d.pressure_sensor_size, "m",
      "extent along the wall of the sensor's face: p_right is the mean wall pressure over it, as "
      "a transducer reads (0: the pressure at pressure_sensor_y itself)")
      .lo = ge(0);
  add("probes.front", KeyType::Bool, d.dam_break_front, "",
      "write front_x (dam-break leading edge from the left wall, m) to probes.csv");

  add("render", KeyType::Section, json::object(), "", "frames and video (slosh render)");
  add("render.field", KeyType::String, "pressure", "",
      "colour by \"pressure\", \"stress\" or \"speed\"")
      .choices = {"pressure", "stress", "speed"};
  add("render.frame", KeyType::String, "lab", "",
      "\"lab\" (the tank rolls on screen) or \"tank\" (drawn in the tank frame)")
      .choices = {"lab", "tank"};
  auto pixels = [&](const std::string& key, int def, const std::string& doc) {
    KeySpec& k = add(key, KeyType::Integer, def, "px", doc);
    k.lo = ge(16);
    k.hi = le(8192);
  };
  pixels("render.width", 1280, "frame width");
  pixels("render.height", 720, "frame height");
  {
    KeySpec& k = add("render.fps", KeyType::Integer, 30, "1/s", "video frame rate");
    k.lo = ge(1);
    k.hi = le(240);
  }
  add("render.pressure_range", KeyType::Range, json::array({0, 1500}), "Pa",
      "colour-map range [min, max] for pressure");
  add("render.stress_range", KeyType::Range, json::array({0, 1e5}), "Pa",
      "colour-map range [min, max] for the solid's von Mises stress");
  add("render.speed_range", KeyType::Range, json::array({0, 0.5}), "m/s",
      "colour-map range [min, max] for speed");
  return s;
}

struct Schema {
  std::vector<KeySpec> keys;
  std::map<std::string, std::size_t> index;
  std::map<std::string, std::vector<const KeySpec*>> children;  // section key -> direct keys
};

const Schema& schema() {
  static const Schema sch = [] {
    Schema out;
    out.keys = make_schema();
    for (std::size_t i = 0; i < out.keys.size(); ++i) out.index[out.keys[i].key] = i;
    for (const KeySpec& k : out.keys) {
      if (k.key.size() >= 2 && k.key.compare(k.key.size() - 2, 2, "[]") == 0) continue;
      const auto dot = k.key.rfind('.');
      const std::string parent = dot == std::string::npos ? "" : k.key.substr(0, dot);
      out.children[parent].push_back(&k);
    }
    return out;
  }();
  return sch;
}

bool is_index(const std::string& seg) {
  return !seg.empty() && seg.find_first_not_of("0123456789") == std::string::npos;
}

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// A path is known if the schema has it, or it indexes into a point / range / list.
bool known_key(const std::string& schema_key) {
  if (find_spec(schema_key)) return schema_key != "extends";
  if (schema_key.size() > 2 && schema_key.compare(schema_key.size() - 2, 2, "[]") == 0) {
    const KeySpec* parent = find_spec(schema_key.substr(0, schema_key.size() - 2));
    return parent && (parent->type == KeyType::Point || parent->type == KeyType::Range);
  }
  return false;
}

void record_origins(const json& layer, const std::string& path, const std::string& file,
                    Origins& origins) {
  if (!path.empty()) {
    origins[path] = file;
    // a replaced value takes the deeper keys of the base with it
    const std::string prefix = path + ".";
    for (auto it = origins.lower_bound(prefix);
         it != origins.end() && it->first.compare(0, prefix.size(), prefix) == 0;)
      it = origins.erase(it);
  }
  if (layer.is_object())
    for (auto it = layer.begin(); it != layer.end(); ++it)
      record_origins(it.value(), join(path, it.key()), file, origins);
}

void merge_into(json& base, const json& over) {
  if (!base.is_object() || !over.is_object()) {
    base = over;
    return;
  }
  for (auto it = over.begin(); it != over.end(); ++it) {
    if (base.contains(it.key()))
      merge_into(base[it.key()], it.value());
    else
      base[it.key()] = it.value();
  }
}

// Rejects what would make the parser or the loader's recursion run away: nesting deeper than a
// scene needs, and a key given twice in one object (JSON keeps the last silently).
class ParseGuard {
 public:
  explicit ParseGuard(std::string name) : name_(std::move(name)) {}

  bool operator()(int depth, json::parse_event_t event, json& parsed) {
    if (depth > kMaxSceneDepth)
      throw SceneError(name_, path(),
                       "nested deeper than " + std::to_string(kMaxSceneDepth) +
                           " levels (a scene needs a handful)");
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.push_back({true, {}, {}, 0});
        break;
      case json::parse_event_t::array_start:
        frames_.push_back({false, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw SceneError(name_, path(), "given twice in the same object (each key once)");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        next_item();
        break;
      case json::parse_event_t::value:
        next_item();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index;
  };
  void next_item() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) p = join(p, f.object ? f.key : std::to_string(f.index));
    return p;
  }
  std::string name_;
  std::vector<Frame> frames_;
};

json load_layer(const fs::path& file, std::vector<fs::path>& stack, Origins& origins,
                const std::string& referrer) {
  const std::string name = file.string();
  if (!valid_utf8(name))
    throw SceneError(referrer.empty() ? "(scene file)" : referrer,
                     referrer.empty() ? "" : "extends",
                     "the file name is not valid UTF-8 (it goes into run.json): rename the file");
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(file, ec);
  for (const fs::path& p : stack) {
    if (p == canon) {
      std::string chain;
      for (const fs::path& q : stack) chain += q.filename().string() + " -> ";
      throw SceneError(name, "extends", "cycle of extends: " + chain + file.filename().string());
    }
  }
  if (stack.size() >= kMaxExtendsChain)
    throw SceneError(referrer, "extends",
                     "a chain of more than " + std::to_string(kMaxExtendsChain) +
                         " scenes extending each other (expected a few)");
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    if (!referrer.empty())
      throw SceneError(referrer, "extends",
                       "cannot read the base scene " + name + " (" + std::strerror(errno) + ")");
    throw SceneError(name, "",
                     std::string("cannot read the scene file (") + std::strerror(errno) + ")");
  }
  // read at most one byte past the limit: /dev/zero or a huge file is refused, not slurped
  std::string text(kMaxSceneBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw SceneError(name, "", "cannot read the scene file (a directory?)");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxSceneBytes)
    throw SceneError(name, "",
                     "larger than " + std::to_string(kMaxSceneBytes / 1024) +
                         " KiB: not a scene file (scenes are a few KiB)");
  json doc = parse_scene_text(text, name);

  json result = json::object();
  if (doc.contains("extends") && !doc["extends"].is_null()) {
    if (!doc["extends"].is_string())
      throw SceneError(name, "extends",
                       "expected a path (string) of a base scene, got " + shorten(doc["extends"]));
    const fs::path base_file =
        (file.parent_path() / doc["extends"].get<std::string>()).lexically_normal();
    stack.push_back(canon);
    result = load_layer(base_file, stack, origins, name);
    stack.pop_back();
    result.erase("name");  // a scene's name is its own
    origins.erase("name");
  }
  doc.erase("extends");
  record_origins(doc, "", name, origins);
  merge_into(result, doc);
  return result;
}

// Fills defaults and checks one value against its schema entry.
class Resolver {
 public:
  Resolver(std::string file, const Origins& origins) : file_(std::move(file)), origins_(origins) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw SceneError(origin(path), path, message);
  }

  // The file that gave `path` (or its nearest parent); the scene file itself otherwise.
  std::string origin(const std::string& path) const {
    std::string p = path;
    while (!p.empty()) {
      const auto it = origins_.find(p);
      if (it != origins_.end()) return it->second;
      const auto dot = p.rfind('.');
      p = dot == std::string::npos ? "" : p.substr(0, dot);
    }
    return file_;
  }

  json resolve(const KeySpec& spec, const json* value, const std::string& path) const {
    if (!value) {
      if (spec.required) fail(path, "required: expected " + spec.expected());
      if (spec.type == KeyType::Section && !spec.nullable) {
        const json empty = json::object();
        return resolve(spec, &empty, path);
      }
      return spec.default_value;
    }
    const json& v = *value;
    auto wrong = [&]() { fail(path, "expected " + spec.expected() + ", got " + shorten(v)); };
    if (v.is_null()) {
      if (!spec.nullable) wrong();
      return nullptr;
    }
    switch (spec.type) {
      case KeyType::Section: {
        if (!v.is_object()) wrong();
        const auto& kids = schema().children.at(spec.key);
        for (auto it = v.begin(); it != v.end(); ++it) {
          bool found = false;
          for (const KeySpec* k : kids)
            found = found || k->key == join(spec.key, it.key()) ||
                    (spec.key.empty() && k->key == it.key());
          if (!found) {
            std::string names;
            for (const KeySpec* k : kids)
              names += (names.empty() ? "" : ", ") + k->key.substr(k->key.rfind('.') + 1);
            fail(join(path, it.key()), "unknown key (known here: " + names + ")");
          }
        }
        json out = json::object();
        for (const KeySpec* k : kids) {
          const std::string leaf = k->key.substr(k->key.rfind('.') + 1);
          const auto it = v.find(leaf);
          out[leaf] = resolve(*k, it == v.end() ? nullptr : &*it, join(path, leaf));
        }
        return out;
      }
      case KeyType::List: {
        if (!v.is_array()) wrong();
        if (v.size() > kMaxListItems)
          fail(path, "expected at most " + std::to_string(kMaxListItems) + " items, got " +
                         std::to_string(v.size()));
        const KeySpec* item = find_spec(spec.key + "[]");
        json out = json::array();
        for (std::size_t i = 0; i < v.size(); ++i)
          out.push_back(resolve(*item, &v[i], join(path, std::to_string(i))));
        return out;
      }
      case KeyType::Number: {
        if (!v.is_number() || !std::isfinite(v.get<double>()) || !in_bounds(spec, v.get<double>()))
          wrong();
        return v.get<double>();
      }
      case KeyType::Integer: {
        if (!v.is_number()) wrong();
        const double x = v.get<double>();
        // beyond 2^53 a double holds no exact integer, and a long may not hold it at all
        if (!std::isfinite(x) || std::floor(x) != x || std::abs(x) > 9007199254740992.0 ||
            !in_bounds(spec, x))
          wrong();
        const long n = static_cast<long>(x);
        if (spec.even && n % 2 != 0) wrong();
        return n;
      }
      case KeyType::Bool:
        if (!v.is_boolean()) wrong();
        return v;
      case KeyType::String: {
        if (!v.is_string()) wrong();
        if (!spec.choices.empty()) {
          bool ok = false;
          for (const std::string& c : spec.choices) ok = ok || c == v.get<std::string>();
          if (!ok) wrong();
        }
        return v;
      }
      case KeyType::Point:
      case KeyType::Range: {
        if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
            !std::isfinite(v[0].get<double>()) || !std::isfinite(v[1].get<double>()))
          wrong();
        if (spec.type == KeyType::Range) {
          const double lo = v[0].get<double>(), hi = v[1].get<double>();
          // a width below a millionth of the values cannot be divided into ticks or colours
          if (!(lo < hi) || !(hi - lo >= 1e-6 * std::max(std::abs(lo), std::abs(hi))))
            fail(path, "expected " + spec.expected() +
                           ", wider than a millionth of its values, got " + shorten(v));
        }
        return json::array({v[0].get<double>(), v[1].get<double>()});
      }
    }
    wrong();
    return nullptr;
  }

 private:
  static bool in_bounds(const KeySpec& spec, double x) {
    if (spec.lo && (spec.lo->inclusive ? x < spec.lo->value : x <= spec.lo->value)) return false;
    if (spec.hi && (spec.hi->inclusive ? x > spec.hi->value : x >= spec.hi->value)) return false;
    return true;
  }

  std::string file_;
  const Origins& origins_;
};

// Checks that need more than one key: rectangles inside the tank, sensor on the wall, ...
void check_geometry(const json& r, const Resolver& res) {
  const double w = r["tank"]["width"], h = r["tank"]["height"];
  const double tol = 1e-9 * (w + h);  // round-off in the scene's decimal coordinates
  const std::string box = "[0, " + fmt_number(w) + "] x [0, " + fmt_number(h) + "]";
  auto check_rects = [&](const json& list, const std::string& path) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = join(path, std::to_string(i));
      const json& lo = list[i]["min"];
      const json& hi = list[i]["max"];
      for (const auto& [corner, key] : {std::pair<const json*, const char*>{&lo, "min"},
                                        std::pair<const json*, const char*>{&hi, "max"}}) {
        const double x = (*corner)[0], y = (*corner)[1];
        if (x < -tol || x > w + tol || y < -tol || y > h + tol)
          res.fail(join(item, key),
                   "expected a point inside the tank " + box + ", got " + shorten(*corner));
      }
      if (!(hi[0].get<double>() > lo[0].get<double>() && hi[1].get<double>() > lo[1].get<double>()))
        res.fail(join(item, "max"), "expected a point above and right of min " + shorten(lo) +
                                        " (max > min in x and y), got " + shorten(hi));
    }
  };
  check_rects(r["fluid"]["blocks"], "fluid.blocks");
  check_rects(r["walls"], "walls");
  check_rects(r["solids"], "solids");

  const double sensor = r["probes"]["pressure_sensor_y"];
  if (sensor > h)
    res.fail("probes.pressure_sensor_y", "expected a height in [0, " + fmt_number(h) +
                                             "] (on the right wall), got " + fmt_number(sensor));
  const double sensor_face = r["probes"]["pressure_sensor_size"];
  const double room = 2 * std::min(sensor, h - sensor);
  if (sensor_face > room + tol)
    res.fail("probes.pressure_sensor_size", "expected a face size in [0, " + fmt_number(room) +
                                                "] (the face centred at pressure_sensor_y " +
                                                fmt_number(sensor) +
                                                " m within the right wall's [0, " + fmt_number(h) +
                                                "] m), got " + fmt_number(sensor_face));

  const json& wave = r["fluid"]["surface_wave"];
  if (!wave.is_null()) {
    const json& blocks = r["fluid"]["blocks"];
    if (blocks.empty())
      res.fail("fluid.surface_wave", "expected null: there are no fluid.blocks to shape");
    double top = 0;
    for (const json& b : blocks) top = std::max(top, b["max"][1].get<double>());
    const double a = std::abs(wave["amplitude"].get<double>());
    if (!(a < top) || top + a > h + tol)
      res.fail("fluid.surface_wave.amplitude",
               "expected |amplitude| < the fill depth " + fmt_number(top) +
                   " with the crest inside the tank (height " + fmt_number(h) + "), got " +
                   shorten(wave["amplitude"]));
  }

  // bodies: a solid inside a wall or another solid holds no particles of its own
  auto overlap = [&](const json& a, const json& b) {
    auto span = [&](int d) {
      return std::min(a["max"][d].get<double>(), b["max"][d].get<double>()) -
             std::max(a["min"][d].get<double>(), b["min"][d].get<double>());
    };
    return span(0) > tol && span(1) > tol;
  };
  const json& solids = r["solids"];
  const json& walls = r["walls"];
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const std::string item = join("solids", std::to_string(i));
    for (std::size_t k = 0; k < i; ++k)
      if (overlap(solids[i], solids[k]))
        res.fail(item, "expected a solid apart from the others, got one overlapping solids." +
                           std::to_string(k));
    for (std::size_t k = 0; k < walls.size(); ++k)
      if (overlap(solids[i], walls[k]))
        res.fail(item, "expected a solid outside the walls, got one overlapping walls." +
                           std::to_string(k));
    // a clamped side lies on a tank face or on the face of a wall rectangle it touches
    const json& s = solids[i];
    const double x0 = s["min"][0], y0 = s["min"][1], x1 = s["max"][0], y1 = s["max"][1];
    for (std::size_t c = 0; c < s["clamp"].size(); ++c) {
      const std::string side = s["clamp"][c];
      const bool vertical = side == "left" || side == "right";  // the side's line is x = const
      const double at = side == "bottom" ? y0 : side == "top" ? y1 : side == "left" ? x0 : x1;
      const double tank_face = side == "bottom" || side == "left" ? 0 : side == "top" ? h : w;
      bool held = std::abs(at - tank_face) <= tol;
      for (const json& wall : walls) {
        const int d = vertical ? 0 : 1;
        // the wall's face that meets this side: its max for bottom/left, its min for top/right
        const double face = side == "bottom" || side == "left" ? wall["max"][d].get<double>()
                                                               : wall["min"][d].get<double>();
        const int e = 1 - d;  // along the side: the two must share a stretch
        const double lo = std::max(wall["min"][e].get<double>(), s["min"][e].get<double>());
        const double hi = std::min(wall["max"][e].get<double>(), s["max"][e].get<double>());
        held = held || (std::abs(at - face) <= tol && hi - lo > tol);
      }
      if (!held)
        res.fail(join(join(item, "clamp"), std::to_string(c)),
                 "expected a side on a tank face or on a wall, got \"" + side + "\" at " +
                     (vertical ? "x = " : "y = ") + fmt_number(at) + " m, which touches neither");
    }
  }

  const std::string name = r["name"];
  if (name.empty() || name == "." || name == ".." || name.find_first_of("/\\") != std::string::npos)
    res.fail("name", "expected a non-empty name without '/' (it names the run directory), got " +
                         shorten(r["name"]));
}

// A run must be able to finish: its steps (fixed, or at least time.end / dt_max) are bounded,
// and so are the outputs it writes.
void check_duration(const json& r, const Resolver& res, std::vector<std::string>* warnings) {
  const json& t = r["time"];
  const double end = t["end"];
  char buf[64];
  if (!t["fixed_dt"].is_null()) {
    const double steps = end / t["fixed_dt"].get<double>();
    std::snprintf(buf, sizeof buf, "%.3g", steps);
    if (!(steps <= kMaxSteps))
      res.fail("time.fixed_dt", "expected at most " + fmt_number(kMaxSteps) +
                                    " steps to time.end, got " + buf + " steps");
    if (steps > kWarnSteps && warnings)
      warnings->push_back("key \"time.fixed_dt\": " + std::string(buf) +
                          " steps to time.end: a long run");
  } else {
    const double at_least = end / t["dt_max"].get<double>();
    std::snprintf(buf, sizeof buf, "%.3g", at_least);
    if (!(at_least <= kMaxSteps))
      res.fail("time.dt_max", "expected at most " + fmt_number(kMaxSteps) +
                                  " steps to time.end, got at least " + buf + " steps");
    // the Courant bound with the speed of a wave as deep as the tank, sqrt(g H)
    const double l0 = r["resolution"]["l0"], g = r["gravity"], H = r["tank"]["height"];
    const double dt =
        std::min(t["dt_max"].get<double>(), t["courant"].get<double>() * l0 / std::sqrt(g * H));
    const double estimate = end / dt;
    std::snprintf(buf, sizeof buf, "%.3g", estimate);
    if (estimate > kWarnSteps && warnings)
      warnings->push_back("key \"time.end\": about " + std::string(buf) +
                          " adaptive steps (Courant number, waves of speed sqrt(g H)): a long run");
  }
  for (const char* key : {"probe_interval", "snapshot_interval"}) {
    const double n = end / r["output"][key].get<double>();
    if (!(n <= 1e6)) {
      std::snprintf(buf, sizeof buf, "%.3g", n);
      res.fail(std::string("output.") + key,
               "expected at most 1e6 outputs to time.end, got " + std::string(buf));
    }
  }
}

Rect to_rect(const json& j) {
  Rect r;
  r.min = {j["min"][0].get<double>(), j["min"][1].get<double>()};
  r.max = {j["max"][0].get<double>(), j["max"][1].get<double>()};
  return r;
}

}  // namespace

std::string KeySpec::expected() const {
  std::string out;
  switch (type) {
    case KeyType::Section:
      out = "an object";
      break;
    case KeyType::List:
      out = find_spec(key + "[]") && find_spec(key + "[].min") ? "a list of rectangles" : "a list";
      break;
    case KeyType::Number:
    case KeyType::Integer: {
      out = type == KeyType::Number ? "a number" : even ? "an even integer" : "an integer";
      if (lo && hi)
        out += " in " + std::string(lo->inclusive ? "[" : "(") + fmt_number(lo->value) + ", " +
               fmt_number(hi->value) + (hi->inclusive ? "]" : ")");
      else if (lo)
        out += (lo->inclusive ? " >= " : " > ") + fmt_number(lo->value);
      else if (hi)
        out += (hi->inclusive ? " <= " : " < ") + fmt_number(hi->value);
      break;
    }
    case KeyType::Bool:
      out = "true or false";
      break;
    case KeyType::String:
      if (choices.empty()) {
        out = "a string";
      } else {
        out = "one of ";
        for (std::size_t i = 0; i < choices.size(); ++i)
          out += (i ? ", \"" : "\"") + choices[i] + "\"";
      }
      break;
    case KeyType::Point:
      out = "a point [x, y] of two numbers";
      break;
    case KeyType::Range:
      out = "a range [min, max] of two numbers with min < max";
      break;
  }
  if (nullable) out += " or null";
  return out;
}

const std::vector<KeySpec>& scene_schema() {
  return schema().keys;
}

const KeySpec* find_spec(const std::string& schema_key) {
  const Schema& s = schema();
  const auto it = s.index.find(schema_key);
  return it == s.index.end() ? nullptr : &s.keys[it->second];
}

std::string schema_key_of(const std::string& dotted_path) {
  std::string out;
  for (const std::string& seg : split(dotted_path)) {
    if (is_index(seg))
      out += "[]";
    else
      out = join(out, seg);
  }
  return out;
}

json parse_scene_text(const std::string& text, const std::string& name) {
  json doc;
  try {
    doc = json::parse(text, ParseGuard(name), /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::out_of_range& e) {
    throw SceneError(name, "", std::string("a number out of the range of a double: ") + e.what());
  } catch (const json::exception& e) {
    throw SceneError(name, "", std::string("invalid JSON: ") + e.what());
  }
  if (!doc.is_object()) throw SceneError(name, "", "expected a JSON object at the top level");
  return doc;
}

json read_scene_chain(const std::string& file, Origins& origins) {
  std::vector<fs::path> stack;
  return load_layer(fs::path(file), stack, origins, "");
}

void apply_set(json& doc, const std::string& assignment, const std::string& file,
               Origins& origins) {
  const std::string where = file + " (--set)";
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(where, "", "expected KEY=VALUE, got \"" + assignment + "\"");
  if (!valid_utf8(assignment))
    throw SceneError(where, "", "expected KEY=VALUE in UTF-8, got bytes that are not UTF-8");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (!known_key(schema_key_of(key)))
    throw SceneError(where, key,
                     key == "extends" ? "extends cannot be set (--set applies after extends)"
                                      : "unknown key (scenes/README.md lists the keys)");
  json value;
  try {
    value = json::parse(text, ParseGuard(where));
  } catch (const json::parse_error&) {
    value = text;  // not JSON: a plain string such as smagorinsky
  } catch (const json::out_of_range&) {
    throw SceneError(where, key, "expected a number within the range of a double, got " + text);
  }

  const std::vector<std::string> segs = split(key);
  json* cur = &doc;
  std::string path;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string& seg = segs[i];
    const bool last = i + 1 == segs.size();
    if (is_index(seg)) {
      if (cur->is_null()) *cur = json::array();
      if (!cur->is_array())
        throw SceneError(where, key, "\"" + path + "\" is not a list, it is " + shorten(*cur));
      // more digits than any list holds would overflow stoul: out of range either way
      const std::size_t idx = seg.size() > 9 ? cur->size() + 1 : std::stoul(seg);
      if (idx > cur->size() || (idx == cur->size() && !last))
        throw SceneError(where, key,
                         "index " + seg + " out of range (\"" + path + "\" has " +
                             std::to_string(cur->size()) + " items)");
      if (idx == cur->size()) cur->push_back(nullptr);  // KEY.N=... with N = size appends
      cur = &(*cur)[idx];
    } else {
      if (cur->is_null()) *cur = json::object();  // e.g. tank.motion.period on a still tank
      if (!cur->is_object())
        throw SceneError(where, key, "\"" + path + "\" is not an object, it is " + shorten(*cur));
      cur = &(*cur)[seg];
    }
    path = join(path, seg);
  }
  *cur = value;
  record_origins(value, key, where, origins);
}

json resolve_scene(const json& doc_in, const std::string& file, const Origins& origins,
                   std::vector<std::string>* warnings) {
  json doc = doc_in;
  if (!doc.contains("name")) doc["name"] = fs::path(file).stem().string();
  doc.erase("extends");
  const Resolver res(file, origins);
  KeySpec root;
  root.key = "";
  root.type = KeyType::Section;
  json out = res.resolve(root, &doc, "");
  out.erase("extends");  // flattened
  check_geometry(out, res);
  check_duration(out, res, warnings);
  return out;
}

SceneDesc to_scene_desc(const json& r) {
  SceneDesc d;
  d.name = r["name"];
  d.gravity = r["gravity"];
  d.l0 = r["resolution"]["l0"];
  d.re_factor = r["resolution"]["re_factor"];
  d.re_laplacian_factor = r["resolution"]["re_laplacian_factor"];
  d.neighbour_skin = r["resolution"]["neighbour_skin"];
  d.renumber_interval = r["resolution"]["renumber_interval"];
  d.beta = r["resolution"]["beta"];

  const json& t = r["time"];
  d.t_end = t["end"];
  if (!t["fixed_dt"].is_null()) d.fixed_dt = t["fixed_dt"].get<double>();
  d.courant = t["courant"];
  d.dt_max = t["dt_max"];

  const json& tank = r["tank"];
  d.tank_width = tank["width"];
  d.tank_height = tank["height"];
  d.tank_moving = !tank["motion"].is_null();
  if (d.tank_moving) {
    d.roll_amplitude_deg = tank["motion"]["amplitude_deg"];
    d.roll_period = tank["motion"]["period"];
  }

  const json& f = r["fluid"];
  d.density = f["density"];
  d.viscosity = f["viscosity"];
  for (const json& b : f["blocks"]) d.fluid_blocks.push_back(to_rect(b));
  if (!f["surface_wave"].is_null()) {
    d.surface_wave_amplitude = f["surface_wave"]["amplitude"];
    d.surface_wave_mode = f["surface_wave"]["mode"];
    d.surface_wave_start = f["surface_wave"]["start"] == "velocity" ? SurfaceWaveStart::Velocity
                                                                    : SurfaceWaveStart::Shape;
  }

  for (const json& w : r["walls"]) d.walls.push_back(to_rect(w));
  for (const json& s : r["solids"]) {
    SolidDesc sd;
    sd.rect = to_rect(s);
    sd.density = s["density"];
    sd.youngs_modulus = s["youngs_modulus"];
    sd.poisson_ratio = s["poisson_ratio"];
    for (const json& c : s["clamp"]) {
      const std::string side = c;
      sd.clamp.push_back(side == "bottom" ? Side::Bottom
                         : side == "top"  ? Side::Top
                         : side == "left" ? Side::Left
                                          : Side::Right);
    }
    if (!s["break_strain"].is_null()) sd.break_strain = s["break_strain"].get<double>();
    sd.spacing_ratio = s["spacing_ratio"];
    sd.damping = s["damping"];
    sd.integrator =
        s["integrator"] == "explicit" ? SolidIntegrator::Explicit : SolidIntegrator::Implicit;
    d.solids.push_back(sd);
  }

  d.wall_slip = r["fluid"]["wall_slip"];
  d.turbulence = r["turbulence"]["model"] == "smagorinsky" ? TurbulenceModel::Smagorinsky
                                                           : TurbulenceModel::Laminar;
  d.smagorinsky_cs = r["turbulence"]["cs"];
  d.filter_width_factor = r["turbulence"]["filter_width"];
  d.pressure_source =
      r["pressure"]["source"] == "mixed" ? PressureSource::Mixed : PressureSource::Density;
  d.pressure_gamma = r["pressure"]["gamma"];
  if (!r["pressure"]["relaxation_time"].is_null())
    d.pressure_relaxation_time = r["pressure"]["relaxation_time"].get<double>();
  d.pressure_relaxation = r["pressure"]["relaxation"];
  d.pressure_divergence_weight = r["pressure"]["divergence_weight"];
  d.gradient_correction = r["pressure"]["gradient_correction"];
  d.surface_offset = r["pressure"]["surface_offset"];
  {
    const std::string solver = r["pressure"]["solver"];
    d.pressure_solver = solver == "auto"  ? PressureSolverKind::Auto
                        : solver == "amg" ? PressureSolverKind::Amg
                        : solver == "cg"  ? PressureSolverKind::Cg
                        : solver == "mic" ? PressureSolverKind::Mic
                                          : PressureSolverKind::Cholmod;
  }
  d.cg_tolerance = r["pressure"]["cg_tolerance"];
  d.preconditioner_interval = r["pressure"]["preconditioner_interval"];
  d.collision_distance = r["collision"]["distance"];
  d.collision_restitution = r["collision"]["restitution"];
  if (!r["collision"]["wall_distance"].is_null())
    d.collision_wall_distance = r["collision"]["wall_distance"].get<double>();
  d.probe_interval = r["output"]["probe_interval"];
  d.snapshot_interval = r["output"]["snapshot_interval"];
  d.pressure_sensor_y = r["probes"]["pressure_sensor_y"];
  d.pressure_sensor_size = r["probes"]["pressure_sensor_size"];
  d.dam_break_front = r["probes"]["front"];
  return d;
}

std::string schema_markdown() {
  auto type_name = [](const KeySpec& k) -> std::string {
    switch (k.type) {
      case KeyType::Section:
        return "object";
      case KeyType::Number:
        return "number";
      case KeyType::Integer:
        return "integer";
      case KeyType::Bool:
        return "bool";
      case KeyType::String:
        return "string";
      case KeyType::Point:
        return "[x, y]";
      case KeyType::Range:
        return "[min, max]";
      case KeyType::List:
        return "list";
    }
    return "";
  };
  std::string out = "| key | type | default | unit | meaning |\n|---|---|---|---|---|\n";
  for (const KeySpec& k : scene_schema()) {
    std::string def;
    if (k.required)
      def = "required";
    else if (k.key == "name")
      def = "the file name without .json";
    else if (k.key == "extends")
      def = "none";
    else if (k.default_value.is_number())
      def = "`" + fmt_number(k.default_value.get<double>()) + "`";
    else if (k.default_value.is_array() && k.default_value.size() == 2 &&
             k.default_value[0].is_number())
      def = "`[" + fmt_number(k.default_value[0].get<double>()) + ", " +
            fmt_number(k.default_value[1].get<double>()) + "]`";
    else if (!k.default_value.is_null() && k.type != KeyType::Section)
      def = "`" + k.default_value.dump() + "`";
    else if (k.nullable)
      def = "`null`";
    out += "| `" + k.key + "` | " + type_name(k) + " | " + def + " | " + k.unit + " | " + k.doc;
    const bool plain = k.type == KeyType::Section || k.type == KeyType::List ||
                       (k.type == KeyType::String && k.choices.empty());
    if (!plain) out += "; " + k.expected();
    out += " |\n";
  }
  return out;
}

ResourceEstimate estimate_resources(const SceneDesc& d) {
  ResourceEstimate e;
  // the tank's lattice (cells of l0) with three wall layers all round; fluid and extra walls take
  // lattice sites (at most all of them), each solid its own finer lattice on top
  const double nx = std::round(d.tank_width / d.l0), ny = std::round(d.tank_height / d.l0);
  e.lattice_sites = (nx + 6) * (ny + 6);
  auto area = [](const Rect& r) { return (r.max.x() - r.min.x()) * (r.max.y() - r.min.y()); };
  double inside = 0;
  for (const Rect& b : d.fluid_blocks) inside += area(b) / (d.l0 * d.l0);
  for (const Rect& w : d.walls) inside += area(w) / (d.l0 * d.l0);
  e.particles = e.lattice_sites - nx * ny + std::min(inside, nx * ny);
  for (const SolidDesc& s : d.solids) {
    const double h = d.l0 * s.spacing_ratio;
    e.particles += std::ceil((s.rect.max.x() - s.rect.min.x()) / h) *
                   std::ceil((s.rect.max.y() - s.rect.min.y()) / h);
  }
  e.bytes = e.particles * kBytesPerParticle;
  return e;
}

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  return 0;  // unknown
}

void check_resources(const SceneDesc& d, const std::string& file, double available_bytes) {
  const ResourceEstimate e = estimate_resources(d);
  char buf[300];
  if (!(e.lattice_sites <= kMaxLatticeSites)) {
    std::snprintf(buf, sizeof buf,
                  "expected a spacing giving at most %.0e lattice sites in the tank, got about "
                  "%.3g at l0 = %g m",
                  kMaxLatticeSites, e.lattice_sites, d.l0);
    throw SceneError(file, "resolution.l0", buf);
  }
  if (!(e.particles <= kMaxParticles)) {
    std::snprintf(buf, sizeof buf,
                  "expected a spacing giving at most %.0e particles, got about %.3g (%.3g GB) at "
                  "l0 = %g m",
                  kMaxParticles, e.particles, e.bytes / 1e9, d.l0);
    throw SceneError(file, "resolution.l0", buf);
  }
  if (available_bytes > 0 && e.bytes > available_bytes) {
    std::snprintf(buf, sizeof buf,
                  "about %.3g particles need about %.3g GB, more than the %.3g GB of memory "
                  "available (MemAvailable): expected a coarser l0 than %g m",
                  e.particles, e.bytes / 1e9, available_bytes / 1e9, d.l0);
    throw SceneError(file, "resolution.l0", buf);
  }
}

LoadedScene load_scene(const std::string& file, const std::vector<std::string>& sets) {
  Origins origins;
  json doc = read_scene_chain(file, origins);
  for (const std::string& s : sets) apply_set(doc, s, file, origins);
  LoadedScene out;
  out.file = file;
  out.resolved = resolve_scene(doc, file, origins, &out.warnings);
  out.desc = to_scene_desc(out.resolved);
  check_resources(out.desc, file, available_memory_bytes());
  return out;
}

}  // namespace slosh::app
