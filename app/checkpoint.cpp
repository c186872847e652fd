#include "checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace slosh::app {
namespace {
constexpr char kMagic[] = "slosh-checkpoint-1";
}

std::string checkpoint_identity(const LoadedScene& scene) {
  nlohmann::json doc = scene.resolved;
  if (doc.contains("time") && doc["time"].is_object()) doc["time"].erase("end");
  return doc.dump();
}

void write_checkpoint(const std::string& path, const std::string& identity,
                      const Simulation& sim, const std::function<void(StateWriter&)>& extra) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot be written");
    StateWriter w(out);
    w(std::string(kMagic), identity);
    if (extra) extra(w);
    sim.save_state(out);
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot be replaced: " + ec.message());
}

bool read_checkpoint(const std::string& path, const std::string& identity, Simulation& sim,
                     const std::function<void(StateReader&)>& extra) {
  if (!std::filesystem::exists(path)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  StateReader r(in, path);
  std::string magic, scene;
  r(magic);
  if (magic != kMagic) r.fail("not a slosh checkpoint (or of another version)");
  r(scene);
  if (scene != identity)
    r.fail("belongs to another scene or other --set values (remove it to start afresh)");
  if (extra) extra(r);
  sim.load_state(in, path);
  return true;
}

}  // namespace slosh::app
