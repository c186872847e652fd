#include "app/run_driver.h"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>
#include <optional>
#include <ostream>
#include <sstream>
#include <utility>
#include <vector>

#include "app/build_info.h"
#include "app/checkpoint.h"
#include "app/html_page.h"
#include "app/run_info.h"
#include "app/summary.h"
#include "sim/io/snapshot.h"
#include "sim/simulation.h"
#include "sim/solid/elastic_solid.h"

#ifndef SLOSH_VERSION
#define SLOSH_VERSION "unknown"
#endif

namespace slosh::app {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

// SIGINT and SIGTERM end a run as a failure would, with its state saved: a handler can only set a
// flag, so this is the one process-wide variable. A second signal kills at once (SA_RESETHAND).
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
  stop_signal = sig;
}

class StopSignals {  // installed for one run, the previous handlers restored after it
 public:
  StopSignals() {
    stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  int caught() const { return stop_signal; }

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[40];
  const long n = std::lround(s);
  if (n >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", n / 3600, n / 60 % 60);
  else if (n >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", n / 60, n % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", n);
  return buf;
}

// Written to a temporary file and renamed, so a crash never leaves half a file behind.
void write_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + tmp.string() + " (disk full?)");
  }
  fs::rename(tmp, path);
}

class Progress {
 public:
  // t_start: where this process started (a resumed run's checkpoint), for the rate and ETA
  Progress(double t_start, double t_end, bool tty, std::ostream& log)
      : t_start_(t_start),
        t_end_(t_end),
        tty_(tty),
        log_(log),
        start_(Clock::now()),
        last_(start_) {}

  void update(double t, long steps) {
    if (first_step_ < 0) first_step_ = steps - 1;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const double frac = std::min(1.0, t / t_end_);
    if (tty_) {
      if (since < 0.2) return;  // redraw a few times a second, not every step
      draw(t, steps, frac, now);
    } else {
      const int decile = static_cast<int>(frac * 10);
      if (decile <= last_decile_ && since < 30) return;
      last_decile_ = std::max(decile, last_decile_);
      draw(t, steps, frac, now);
    }
    last_ = now;
  }

  void finish(double t, long steps) {
    const double frac = std::min(1.0, t / t_end_);
    if (tty_ || static_cast<int>(frac * 10) > last_decile_) draw(t, steps, frac, Clock::now());
    if (tty_) log_ << '\n';
    log_.flush();
  }

 private:
  void draw(double t, long steps, double frac, Clock::time_point now) {
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double rate = wall > 0 ? (steps - std::max(first_step_, 0L)) / wall : 0;
    const double done = (t - t_start_) / (t_end_ - t_start_);
    const double eta = done > 0 ? wall * (1 - done) / done : NAN;
    char line[200];
    if (tty_) {
      constexpr int kWidth = 30;
      const int fill = static_cast<int>(frac * kWidth);
      const std::string bar = std::string(fill, '#') + std::string(kWidth - fill, '-');
      std::snprintf(line, sizeof line, "\r%5.1f%% [%s] t %.3f / %.3f s  %.0f steps/s  ETA %s   ",
                    100 * frac, bar.c_str(), t, t_end_, rate, duration(eta).c_str());
      log_ << line << std::flush;
    } else {
      std::snprintf(line, sizeof line,
                    "slosh: %5.1f%%  t = %.3f / %.3f s  %ld steps  %.0f steps/s  ETA %s\n",
                    100 * frac, t, t_end_, steps, rate, duration(eta).c_str());
      log_ << line << std::flush;
    }
  }

  double t_start_, t_end_;
  long first_step_ = -1;  // steps before this process's first
  bool tty_;
  std::ostream& log_;
  Clock::time_point start_, last_;
  int last_decile_ = 0;
};

// Output times t_k = k * interval; crossing one emits it (one row even if a step skips several).
struct OutputClock {
  explicit OutputClock(double every) : interval(every) {}
  bool due(double t) const { return t >= next * interval - 1e-9 * interval; }
  void advance(double t) {
    next = std::max(next + 1, static_cast<long>(std::floor(t / interval + 1e-9)) + 1);
  }
  double interval;
  long next = 0;  // index of the next output time
};

// probes.csv back to its header and first `rows` rows: a resumed run goes on from there
void cut_probes(const fs::path& path, long rows) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string() + " to resume");
  std::string text, line;
  for (long k = 0; k <= rows && std::getline(in, line); ++k) text += line + '\n';
  write_atomic(path, text);
}

struct RunRecord {
  json scene;
  std::string scene_file;
  int threads = 0;
  std::string status = "running";
  std::optional<std::string> error;
  double wall_s = 0;
  long steps = 0;
  double simulated_s = 0;
  long neighbour_searches = 0;  // in this process (a resumed run counts from its resume)
  ParticleCounts counts;
  StageTimings stages;
  json solid_steps = json::array();  // per solid, SolidStepCounts (elastic_solid.h)
  double n0 = 0, lambda = 0;
  std::string pressure_solver;  // the one the run uses (the scene's "auto" resolved)
  long snapshots = 0, probe_rows = 0;
  long wall_crossings = 0;  // fluid particles put back inside the walls: should stay 0
  std::vector<std::string> warnings;
  std::string render = "pending";
  json invocation;                 // run_info.h
  json preview = nullptr;          // preview.h: what --preview changed
  json summary = nullptr;          // summary.h, once the run ended
  double render_wall_s = 0;        // after the simulation: the remaining frames, plots, video
  FrameSink::Times render_thread;  // the frames drawn while the run went

  json to_json() const {
    json j;
    j["version"] = SLOSH_VERSION;
    j["build"] = build_info();  // commit, compiler, build type
    j["scene_file"] = scene_file;
    j["scene"] = scene;
    j["status"] = status;
    j["error"] = error ? json(*error) : json(nullptr);
    j["timing"] = {{"wall_s", wall_s},
                   {"steps", steps},
                   {"simulated_s", simulated_s},
                   {"stages_s",
                    {{"neighbours", stages.neighbours},
                     {"explicit_forces", stages.explicit_forces},
                     {"pressure", stages.pressure},
                     {"solid", stages.solid},
                     {"correction", stages.correction}}},
                   {"pressure_iterations", stages.pressure_iterations},
                   {"solid_steps", solid_steps},
                   {"neighbour_searches", neighbour_searches},
                   {"render_s", render_wall_s},
                   {"render_thread_s", render_thread.busy_s},
                   {"render_wait_s", render_thread.wait_s}};
    j["invocation"] = invocation;
    j["preview"] = preview;
    j["summary"] = summary;
    // wall counts the dummy particles behind the walls too; dummy says how many of them
    j["particles"] = {{"fluid", counts.fluid},
                      {"solid", counts.solid},
                      {"wall", counts.wall + counts.dummy},
                      {"dummy", counts.dummy}};
    j["wall_crossings"] = wall_crossings;
    j["warnings"] = warnings;
    j["n0"] = n0;
    j["pressure_solver"] = pressure_solver;
    j["lambda"] = lambda;
    j["threads"] = threads;
    j["outputs"] = {{"probes", "probes.csv"},
                    {"probe_rows", probe_rows},
                    {"snapshots", "snapshots/particles.pvd"},
                    {"snapshot_count", snapshots},
                    {"render", render}};
    return j;
  }
};

}  // namespace

std::string default_run_dir(const LoadedScene& scene) {
  return (fs::path("out") / scene.desc.name).string();
}

std::string probes_header(bool front) {
  std::string h =
      "t,roll_deg,tip_dx,tip_dy,wave_right,wave_left,p_right,broken_bonds,kinetic_energy";
  if (front) h += ",front_x";
  return h;
}

std::string probes_row(const Probes& p, double t, bool front) {
  auto opt = [](const std::optional<double>& v) { return v ? number(*v) : std::string(); };
  std::string r = number(t) + ',' + number(p.roll_deg) + ',' + opt(p.tip_dx) + ',' + opt(p.tip_dy) +
                  ',' + number(p.wave_right) + ',' + number(p.wave_left) + ',' + number(p.p_right) +
                  ',' + std::to_string(p.broken_bonds) + ',' + number(p.kinetic_energy);
  if (front) r += ',' + opt(p.front_x);
  return r;
}

int run_scene(const LoadedScene& scene, const RunOptions& options, std::ostream& log) {
  const SceneDesc& desc = scene.desc;
  const fs::path dir =
      options.out_dir.empty() ? fs::path(default_run_dir(scene)) : fs::path(options.out_dir);

  // build the particles first: a scene the solver rejects leaves no run directory behind
  std::optional<Simulation> sim;
  try {
    sim.emplace(desc);
  } catch (const std::invalid_argument& e) {
    log << "slosh: " << scene.file << ": invalid scene: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    log << "slosh: " << scene.file << ": key \"resolution.l0\": expected a spacing whose "
        << "particles fit in memory, got l0 = " << number(desc.l0) << " m (about "
        << number(estimate_resources(desc).particles) << " particles): out of memory\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    log << "slosh: " << scene.file << ": setting up the simulation failed: " << e.what() << '\n';
    return kExitSimulationFailed;
  }

  // what the run keeps beside the simulation in its checkpoint: the output schedule so far
  const fs::path ck_path = dir / "checkpoint.bin";
  const std::string identity = checkpoint_identity(scene);
  OutputClock probe_clock(desc.probe_interval), snap_clock(desc.snapshot_interval);
  std::vector<std::pair<double, std::string>> series;  // the snapshots' times and files so far
  long probe_rows = 0;
  double wall_saved = 0;  // s, the run's wall time when its checkpoint was written
  auto run_fields = [&](auto& a) {
    a(probe_clock.next, snap_clock.next, probe_rows, series, wall_saved);
  };
  if (options.resume) {
    try {
      auto read = [&](StateReader& r) { run_fields(r); };
      if (!read_checkpoint(ck_path.string(), identity, *sim, read)) {
        log << "slosh: " << ck_path.string()
            << ": no checkpoint to resume (the run ended, or stopped before its first one, "
               "written every "
            << duration(options.checkpoint_every_s) << " of wall time)\n";
        return kExitBadInput;
      }
    } catch (const std::runtime_error& e) {
      log << "slosh: " << e.what() << '\n';
      return kExitBadInput;
    }
  }
  const double wall_before = wall_saved;  // s, the parts before this process

  const fs::path snap_dir = dir / "snapshots";
  try {
    fs::create_directories(snap_dir);
    // stale snapshots (of an earlier run, or past a resumed run's checkpoint) would join the series
    for (const auto& entry : fs::directory_iterator(snap_dir)) {
      const std::string f = entry.path().filename().string();
      if (f.rfind("particles_", 0) != 0 || entry.path().extension() != ".vtp") continue;
      const bool kept = std::any_of(series.begin(), series.end(),
                                    [&](const auto& snap) { return snap.second == f; });
      if (!kept) fs::remove(entry);
    }
    if (!options.resume) fs::remove(ck_path);  // an earlier run's, not this one's
    fs::remove(dir / "live.png");              // an earlier run's latest frame
  } catch (const fs::filesystem_error& e) {
    log << "slosh: cannot create the run directory " << dir << ": " << e.what() << '\n';
    return kExitBadInput;
  }

  RunRecord rec;
  rec.scene = scene.resolved;
  rec.scene_file = scene.file;
  rec.threads = options.threads;
  rec.invocation = run_invocation(options.command_line, options.sets, options.threads);
  rec.preview = options.preview.is_null() ? json(nullptr) : options.preview;
  rec.counts = sim->counts();
  rec.n0 = sim->n0();
  rec.pressure_solver = pressure_solver_name(sim->pressure_solver());
  rec.lambda = sim->lambda();
  rec.render = options.frames ? "pending" : "skipped";
  FrameSink* const frames = options.frames.get();
  rec.warnings = scene.warnings;
  for (const std::string& w : sim->warnings()) rec.warnings.push_back(w);
  for (const std::string& w : rec.warnings)
    log << "slosh: warning: " << scene.file << ": " << w << '\n';
  const fs::path run_json = dir / "run.json";
  auto save_record = [&]() {
    write_atomic(run_json,
                 rec.to_json().dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  };

  const auto start = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  auto sync = [&]() {
    rec.wall_s = wall_before + wall();
    rec.steps = sim->steps();
    rec.simulated_s = sim->time();
    rec.stages = sim->timings();
    rec.neighbour_searches = sim->neighbour_builds();
    rec.solid_steps = json::array();
    for (int k = 0; k < sim->solid_count(); ++k) {
      const SolidStepCounts c = sim->solid_step_counts(k);
      rec.solid_steps.push_back({{"advances", c.advances},
                                 {"implicit_steps", c.implicit_steps},
                                 {"subdivided", c.subdivided},
                                 {"newton_iterations", c.newton_iterations},
                                 {"factorizations", c.factorizations},
                                 {"tangents_reused", c.tangents_reused},
                                 {"explicit_fallbacks", c.explicit_fallbacks},
                                 {"contact_redos", c.contact_redos},
                                 {"explicit_substeps", c.explicit_substeps}});
    }
    rec.wall_crossings = sim->wall_crossings();
    if (frames) rec.render_thread = frames->times();
  };

  std::ofstream probes;
  rec.probe_rows = probe_rows;
  rec.snapshots = static_cast<long>(series.size());

  bool frames_failed = false;
  auto emit = [&]() {
    const double t = sim->time();
    if (probe_clock.due(t)) {
      const std::string row = probes_row(sim->probes(), t, desc.dam_break_front);
      probes << row << '\n';
      probes.flush();  // a crash keeps every row written so far
      if (!probes) throw std::runtime_error("cannot write " + (dir / "probes.csv").string());
      if (frames) frames->probe_row(row);
      ++rec.probe_rows;
      probe_clock.advance(t);
    }
    if (snap_clock.due(t)) {
      char name[40];
      std::snprintf(name, sizeof name, "particles_%06ld.vtp", rec.snapshots);
      Snapshot snap = sim->snapshot();
      // before the first pressure solve the particles carry p = 0; the first frame shows the still
      // fluid's hydrostatic pressure instead, as p_right does (the state itself is not changed)
      if (sim->steps() == 0) fill_hydrostatic_pressure(snap, desc.density, desc.gravity);
      write_vtp((snap_dir / name).string(), snap);
      series.emplace_back(t, name);
      // rewritten after each snapshot so that a crash leaves a valid series
      const fs::path pvd = snap_dir / "particles.pvd";
      const fs::path tmp = snap_dir / "particles.pvd.tmp";
      write_pvd(tmp.string(), series);
      fs::rename(tmp, pvd);
      ++rec.snapshots;
      snap_clock.advance(t);
      if (frames && !frames->snapshot((snap_dir / name).string()) && !frames_failed) {
        frames_failed = true;  // once: the run matters more than its frames
        log << "slosh: warning: rendering failed (" << frames->error()
            << "); the run goes on without frames\n";
      }
    }
  };

  const double t_end = desc.t_end;
  log << "slosh: " << desc.name << ": " << rec.counts.fluid << " fluid, " << rec.counts.solid
      << " solid, " << rec.counts.wall + rec.counts.dummy << " wall particles; " << number(t_end)
      << " s into " << dir << '\n';
  if (options.resume)
    log << "slosh: resuming at t = " << number(sim->time()) << " s (step " << sim->steps()
        << ") from " << ck_path.string() << '\n';
  Progress progress(sim->time(), t_end, options.progress_tty, log);
  double next_live = 0;  // wall s
  bool live_failed = false;
  auto live_update = [&] {
    sync();
    save_record();
    if (options.live && !live_failed && !series.empty()) {
      try {
        options.live(dir.string(), (snap_dir / series.back().second).string());
      } catch (const std::exception& e) {
        live_failed = true;  // once: the run matters more than its preview
        log << "slosh: warning: no live frame (" << e.what() << "); the run goes on\n";
      }
    }
    write_run_page(dir.string());
    next_live = wall() + options.live_every_s;
  };
  double next_checkpoint = options.checkpoint_every_s;
  auto save_checkpoint = [&] {
    probe_rows = rec.probe_rows;
    wall_saved = wall_before + wall();
    write_checkpoint(ck_path.string(), identity, *sim, [&](StateWriter& w) { run_fields(w); });
  };
  StopSignals signals;
  try {
    save_record();
    if (options.resume) {
      cut_probes(dir / "probes.csv", rec.probe_rows);
      probes.open(dir / "probes.csv", std::ios::app);
    } else {
      probes.open(dir / "probes.csv", std::ios::trunc);
      probes << probes_header(desc.dam_break_front) << '\n';
      probes.flush();
      write_atomic(dir / "probes.json", probe_columns_doc(desc.dam_break_front).dump(2) + "\n");
    }
    if (frames) {
      std::vector<std::string> files;
      for (const auto& snap : series) files.push_back((snap_dir / snap.second).string());
      frames->start(dir.string(), files);
    }
    if (!options.resume) emit();
    if (!probes) throw std::runtime_error("cannot write " + (dir / "probes.csv").string());
    while (sim->time() < t_end && !signals.caught()) {
      const double before = sim->time();
      sim->step();
      if (!(sim->time() > before))  // a step that does not advance would loop forever
        throw SimulationError("the time step did not advance (dt = " + number(sim->dt()) + " s)");
      emit();
      if (options.live_every_s > 0 && wall() >= next_live) live_update();
      progress.update(sim->time(), sim->steps());
      if (options.checkpoint_every_s > 0 && wall() >= next_checkpoint) {
        save_checkpoint();
        next_checkpoint = wall() + options.checkpoint_every_s;
      }
    }
    // the end state too: --resume with a later time.end extends the run; a stopped run saves
    // its state whatever the checkpoint interval, so nothing is lost
    if (options.checkpoint_every_s > 0 || signals.caught()) save_checkpoint();
  } catch (const std::exception& e) {
    progress.finish(sim->time(), sim->steps());
    sync();
    rec.status = "failed";
    rec.render = "skipped";
    if (frames) {
      frames->stop();
      rec.render_thread = frames->times();
    }
    std::ostringstream msg;
    msg << "at t = " << number(sim->time()) << " s (step " << sim->steps() << "): " << e.what();
    rec.error = msg.str();
    log << "slosh: " << scene.file << ": the simulation failed " << *rec.error << "\n"
        << "slosh: what was computed up to then is in " << dir << '\n';
    // the state the failure left, outside the regular series: where it went wrong
    try {
      const fs::path failed = snap_dir / "particles_failed.vtp";
      write_vtp(failed.string(), sim->snapshot());
      log << "slosh: the particles at the failure: " << failed << '\n';
    } catch (const std::exception& e2) {
      log << "slosh: could not write the failure snapshot: " << e2.what() << '\n';
    }
    try {
      save_record();
    } catch (const std::exception& e2) {
      log << "slosh: " << e2.what() << '\n';
    }
    write_run_page(dir.string());
    return kExitSimulationFailed;
  }
  progress.finish(sim->time(), sim->steps());
  sync();
  if (const int sig = signals.caught()) {
    rec.status = "interrupted";
    rec.render = "skipped";
    if (frames) {
      frames->stop();
      rec.render_thread = frames->times();
    }
    rec.error = std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") +
                " at t = " + number(sim->time()) + " s (step " + std::to_string(sim->steps()) + ")";
    try {
      save_record();
    } catch (const std::exception& e) {
      log << "slosh: " << e.what() << '\n';
    }
    write_run_page(dir.string());
    log << "slosh: stopped by " << *rec.error << "; the state is saved in " << ck_path.string()
        << ": `slosh run " << scene.file << " --out " << dir.string()
        << " --resume` (with the same --set values) goes on from there\n";
    return 128 + sig;
  }
  rec.status = "ok";
  try {
    RunSummary summary = summarize_run(dir.string());
    summary.wall_s = rec.wall_s;  // run.json on disk has not got it yet
    rec.summary = to_json(summary);
  } catch (const std::exception& e) {
    log << "slosh: warning: no summary figures: " << e.what() << '\n';
  }
  try {
    save_record();
  } catch (const std::exception& e) {
    log << "slosh: " << e.what() << '\n';
    return kExitSimulationFailed;
  }
  log << "slosh: " << desc.name << ": " << rec.steps << " steps, " << number(rec.simulated_s)
      << " s simulated in " << duration(rec.wall_s) << "; wrote " << dir << '\n';

  write_run_page(dir.string());
  if (!frames) return kExitOk;
  const auto render_start = Clock::now();
  const int rc = frames->finish();
  rec.render_wall_s = std::chrono::duration<double>(Clock::now() - render_start).count();
  rec.render_thread = frames->times();
  rec.render = rc == 0 ? "ok" : "failed (status " + std::to_string(rc) + ")";
  if (rc == 0) {
    std::error_code ec;
    fs::remove(dir / "live.png", ec);  // frames/ has them all now
  }
  try {
    save_record();
  } catch (const std::exception& e) {
    log << "slosh: " << e.what() << '\n';
  }
  write_run_page(dir.string());
  return rc;
}

}  // namespace slosh::app
