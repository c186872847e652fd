// Scene files (JSON) -> slosh::SceneDesc. One schema table holds every key with its type, default,
// unit and valid range; the loader flattens `extends` chains, applies --set overrides, fills the
// defaults, validates, and keeps the resolved document for run.json.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/core/scene.h"

namespace slosh::app {

// Bad scene input. what() reads `FILE: key "DOTTED.KEY": expected ..., got ...`.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }  // dotted, list items by index; may be empty

 private:
  std::string file_, key_;
};

enum class KeyType {
  Section,  // object whose keys are the table entries below it
  Number,   // double
  Integer,  // whole number
  Bool,
  String,  // free text or one of `choices`
  Point,   // [x, y]
  Range,   // [lo, hi] with lo < hi
  List,    // items described by the entry KEY[]
};

// Bounds on numbers; a missing bound is unbounded.
struct Bound {
  double value = 0;
  bool inclusive = true;
};

struct KeySpec {
  std::string key;  // dotted path; "[]" stands for any list index, e.g. "solids[].clamp"
  KeyType type = KeyType::Number;
  nlohmann::json default_value;  // used when the key is absent and not required
  bool required = false;
  bool nullable = false;  // null is a valid value (e.g. time.fixed_dt, tank.motion)
  std::optional<Bound> lo, hi;
  std::vector<std::string> choices;  // String: allowed values (empty: any)
  bool even = false;                 // Integer: must be even (video sizes)
  std::string unit;                  // SI unit, "" if dimensionless
  std::string doc;                   // one line for scenes/README.md and error messages

  std::string expected() const;  // e.g. "a number in [0, 0.5)"
};

// Limits on what a scene file may be (scenes/README.md): beyond them the input is refused with
// SceneError before it can exhaust the stack, the memory or the time.
inline constexpr std::size_t kMaxSceneBytes = 1 << 20;  // one scene file
inline constexpr int kMaxSceneDepth = 32;               // JSON nesting
inline constexpr std::size_t kMaxExtendsChain = 32;     // scenes in one extends chain
inline constexpr std::size_t kMaxListItems = 1000;      // fluid.blocks, walls, solids, ...
inline constexpr double kMaxSteps = 1e9;                // time steps a run may take at least
inline constexpr double kWarnSteps = 1e7;               // ... beyond this the loader warns

// The schema: every key a scene understands. Parents come before their children.
const std::vector<KeySpec>& scene_schema();
// The entry for a schema key ("solids[].density"), or nullptr.
const KeySpec* find_spec(const std::string& schema_key);
// "solids.0.density" -> "solids[].density" (numeric segments become "[]").
std::string schema_key_of(const std::string& dotted_path);

struct LoadedScene {
  std::string file;         // as given on the command line
  SceneDesc desc;           // what the solver reads
  nlohmann::json resolved;  // every key, defaults filled, extends flattened, --set applied
  std::vector<std::string> warnings;  // "key \"...\": ..." values that run but may not be meant
};

// What a scene costs before anything is allocated: particles (the tank's wall layers, the fluid
// and wall rectangles' lattice sites, the solids' finer lattices) and memory at kBytesPerParticle
// (about twice the measured cost: baffle_les at l0 = 4 and 2 mm, 6086 and 21088 particles, peak
// resident 71 and 122 MiB, 3.5 KiB a particle more). The tank's lattice is bounded too: the
// particle setup visits every site, and the solver's cell counts are int.
inline constexpr double kMaxParticles = 1e7;
inline constexpr double kMaxLatticeSites = 1e8;
inline constexpr double kBytesPerParticle = 8192;
struct ResourceEstimate {
  double lattice_sites = 0;  // of the tank with its wall layers
  double particles = 0;
  double bytes = 0;
};
ResourceEstimate estimate_resources(const SceneDesc& desc);
// MemAvailable of /proc/meminfo in bytes; 0 if unknown.
double available_memory_bytes();
// Throws SceneError naming resolution.l0 when the estimate exceeds kMaxParticles or
// available_bytes (0: not checked).
void check_resources(const SceneDesc& desc, const std::string& file, double available_bytes = 0);

// Reads `file` (and the scenes it extends), applies `sets` ("KEY=VALUE", in order), fills the
// defaults, validates and checks the resources against the machine's free memory. Throws
// SceneError.
LoadedScene load_scene(const std::string& file, const std::vector<std::string>& sets = {});

// The steps of load_scene, for tests and tools. `origins` maps dotted paths to the file (or
// "--set") that gave them, so a message can name where a bad value came from.
using Origins = std::map<std::string, std::string>;
// One scene file's text -> its JSON object (no extends followed). Throws SceneError naming
// `name` on invalid JSON, a number beyond a double, nesting deeper than kMaxSceneDepth or a key
// given twice.
nlohmann::json parse_scene_text(const std::string& text, const std::string& name);
nlohmann::json read_scene_chain(const std::string& file, Origins& origins);
void apply_set(nlohmann::json& doc, const std::string& assignment, const std::string& file,
               Origins& origins);
// Fills the defaults and validates the merged document (extends already flattened); warnings
// (when given) receives what runs but may not be meant, e.g. a very long run.
nlohmann::json resolve_scene(const nlohmann::json& doc, const std::string& file,
                             const Origins& origins, std::vector<std::string>* warnings = nullptr);
// The schema as a Markdown table (for scenes/README.md: `slosh schema`).
std::string schema_markdown();
// A resolved document -> SceneDesc (no validation beyond what resolve_scene did).
SceneDesc to_scene_desc(const nlohmann::json& resolved);

// The scene key pressure.solver's value for a solver kind ("auto", "mic", "amg", "cg", "cholmod").
const char* pressure_solver_name(PressureSolverKind kind);

}  // namespace slosh::app
