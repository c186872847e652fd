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

#include "scene.h"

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
  Section,     // object whose keys are the table entries below it
  Number,      // double
  Integer,     // whole number
  Bool,
  String,      // free text or one of `choices`
  Point,       // [x, y]
  Range,       // [lo, hi] with lo < hi
  List,        // items described by the entry KEY[]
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
};

// Reads `file` (and the scenes it extends), applies `sets` ("KEY=VALUE", in order), fills the
// defaults and validates. Throws SceneError.
LoadedScene load_scene(const std::string& file, const std::vector<std::string>& sets = {});

// The steps of load_scene, for tests and tools. `origins` maps dotted paths to the file (or
// "--set") that gave them, so a message can name where a bad value came from.
using Origins = std::map<std::string, std::string>;
nlohmann::json read_scene_chain(const std::string& file, Origins& origins);
void apply_set(nlohmann::json& doc, const std::string& assignment, const std::string& file,
               Origins& origins);
// Fills the defaults and validates the merged document (extends already flattened).
nlohmann::json resolve_scene(const nlohmann::json& doc, const std::string& file,
                             const Origins& origins);
// The schema as a Markdown table (for scenes/README.md: `slosh schema`).
std::string schema_markdown();
// A resolved document -> SceneDesc (no validation beyond what resolve_scene did).
SceneDesc to_scene_desc(const nlohmann::json& resolved);

}  // namespace slosh::app
