// Whole-run speed of `slosh run`, today's solver paths against the default ones on the same
// binary, written into BENCHMARKS.md (sections speed-*). Every row is one `slosh run --no-render`
// process: wall time and peak memory from the operating system (wait4), steps and stage times
// from its run.json, tip and wave from its probes.csv. Sections:
//   speed-paths    baffle_les at each --l0 over a window, 1 and 2 threads, "today" (explicit
//                  solid sub-steps, ICCG) against "default" (the scene's defaults)
//   speed-step     the paper's fixed dt = 3e-5 s against the adaptive step (default paths)
//   speed-tolerance the CG tolerance (1e-10, 1e-8, 1e-6) against the probes, ICCG, one thread
//   speed-dambreak dam_break.json at l0 = 2 mm, fixed dt = 1e-4 s, one thread, fluid only
//   speed-busy     the 4 mm default run with and without another two-thread slosh on the machine
//   speed-demo     the demo (scenes/baffle_les.json, 6 s, frames and video; and rendering off),
//                  default threads
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/machine_info.h"
#include "bench/markdown_section.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// What "today" means: the explicit solid and Eigen's incomplete-Cholesky CG, selected by scene
// keys.
const std::vector<std::string> kTodayPaths = {"solids.0.integrator=explicit", "pressure.solver=cg"};
// the multigrid-preconditioned CG and Eigen's incomplete-Cholesky CG, selectable beside the
// default MIC(0)-CG
const std::string kAmg = "pressure.solver=amg";
const std::string kIccg = "pressure.solver=cg";
const std::string kMic = "pressure.solver=mic";

struct Options {
  std::string slosh = SLOSH_BINARY;
  std::string out = "/tmp/slosh_speed_bench";
  std::string markdown = std::string(SLOSH_SOURCE_DIR) + "/BENCHMARKS.md";
  std::vector<double> l0_mm = {4, 2, 1};
  double scale = 1;  // multiplies every window
  std::set<std::string> only;
  bool write = true;
};

// the simulated window (s) of the paths section at each spacing: the old paths' cost grows
// about eightfold per halving of l0
double paths_window(double l0_mm) {
  if (l0_mm >= 4) return 1.0;
  if (l0_mm >= 2) return 0.2;
  return 0.04;
}

struct Process {
  int status = -1;  // exit status, or 128 + signal
  double wall_s = 0;
  double peak_mb = 0;
};

// Runs argv (argv[0] the program) with stdout and stderr into log; waits for it.
Process run_process(const std::vector<std::string>& args, const fs::path& log,
                    const std::vector<std::string>& env = {}) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    for (const std::string& e : env) {
      const auto eq = e.find('=');
      setenv(e.substr(0, eq).c_str(), e.substr(eq + 1).c_str(), 1);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  Process p;
  if (pid < 0) return p;
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  p.peak_mb = usage.ru_maxrss / 1024.0;
  p.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return p;
}

struct Probe {
  std::vector<double> t, tip, wave, p_right;
};

Probe read_probes(const fs::path& csv) {
  Probe p;
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line)) return p;
  std::vector<std::string> names;
  {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  }
  auto column = [&](const std::string& n) {
    return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const int ct = column("t"), ctip = column("tip_dx"), cw = column("wave_right"),
            cp = column("p_right");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream r(line);
    for (std::string c; std::getline(r, c, ',');) f.push_back(c);
    auto num = [&](int c) {
      return c < static_cast<int>(f.size()) && !f[c].empty() ? std::stod(f[c]) : NAN;
    };
    p.t.push_back(num(ct));
    p.tip.push_back(num(ctip));
    p.wave.push_back(num(cw));
    p.p_right.push_back(num(cp));
  }
  return p;
}

double half_range(const std::vector<double>& y) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : y)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  return hi >= lo ? (hi - lo) / 2 : NAN;
}

double max_of(const std::vector<double>& y) {
  double hi = -INFINITY;
  for (double v : y)
    if (std::isfinite(v)) hi = std::max(hi, v);
  return std::isfinite(hi) ? hi : NAN;
}

// largest |a - b| over the common probe times (both runs write rows at the same interval)
double max_difference(const Probe& a, const Probe& b) {
  double d = 0;
  std::map<long, double> at;
  for (std::size_t i = 0; i < b.t.size(); ++i) at[std::lround(b.t[i] * 1e6)] = b.tip[i];
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    const auto it = at.find(std::lround(a.t[i] * 1e6));
    if (it != at.end() && std::isfinite(a.tip[i]) && std::isfinite(it->second))
      d = std::max(d, std::abs(a.tip[i] - it->second));
  }
  return d;
}

// root mean square of a - b over the common rows (both runs write rows at the same times), in %
// of b's peak-to-peak range
double rms_difference_percent(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) sum += (a[i] - b[i]) * (a[i] - b[i]), ++n;
  const double range = 2 * half_range(b);
  return n > 0 && range > 0 ? 100 * std::sqrt(sum / n) / range : NAN;
}

struct Result {
  std::string label;
  Process proc;
  long steps = 0;
  double simulated_s = 0, particles = 0;
  std::map<std::string, double> stage_s;
  long pressure_iterations = 0;  // summed over the steps
  Probe probes;
  bool ok() const { return proc.status == 0 && steps > 0; }
  double ms_per_step(const std::string& stage) const {
    const auto it = stage_s.find(stage);
    return it == stage_s.end() || steps == 0 ? NAN : 1e3 * it->second / steps;
  }
  double wall_per_simulated() const { return proc.wall_s / simulated_s; }
  double mega_particle_steps_per_s() const { return 1e-6 * particles * steps / proc.wall_s; }
};

class Bench {
 public:
  explicit Bench(Options o) : o_(std::move(o)) { fs::create_directories(o_.out); }

  // one `slosh run` of scene with the given settings into OUT/name
  // env: NAME=VALUE set for the run
  Result run(const std::string& name, const std::string& scene,
             const std::vector<std::string>& sets, int threads, bool render = false,
             const std::vector<std::string>& env = {}) {
    const fs::path dir = fs::path(o_.out) / name;
    fs::remove_all(dir);
    std::vector<std::string> args = {o_.slosh, "run", std::string(SLOSH_SOURCE_DIR) + "/" + scene,
                                     "--out", dir.string()};
    if (threads > 0) args.insert(args.end(), {"--threads", std::to_string(threads)});
    if (!render) args.push_back("--no-render");
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    std::cerr << "speed_bench: " << name << " ..." << std::flush;
    fs::create_directories(dir);
    Result r;
    r.label = name;
    r.proc = run_process(args, dir / "slosh.log", env);
    std::ifstream rj(dir / "run.json");
    if (rj) {
      json j;
      try {
        rj >> j;
        r.steps = j["timing"]["steps"].get<long>();
        r.simulated_s = j["timing"]["simulated_s"].get<double>();
        for (auto& [k, v] : j["timing"]["stages_s"].items()) r.stage_s[k] = v.get<double>();
        r.pressure_iterations = j["timing"].value("pressure_iterations", 0L);
        // the particles of the fluid state the PPE and the neighbour lists run over
        r.particles = j["particles"]["fluid"].get<double>() + j["particles"]["wall"].get<double>();
      } catch (const std::exception&) {
      }
    }
    r.probes = read_probes(dir / "probes.csv");
    std::cerr << " exit " << r.proc.status << ", " << fmt(r.proc.wall_s, 1) << " s\n";
    if (!r.ok())
      failures_.push_back(name + " (exit " + std::to_string(r.proc.status) + ", see " +
                          (dir / "slosh.log").string() + ")");
    return r;
  }

  const std::vector<std::string>& failures() const { return failures_; }
  const Options& options() const { return o_; }

  static std::string fmt(double v, int digits) {
    if (!std::isfinite(v)) return "-";
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
  }

 private:
  Options o_;
  std::vector<std::string> failures_;
};

std::string percent(double a, double b) {
  return std::isfinite(a) && std::isfinite(b) && b != 0 ? Bench::fmt(100 * (a - b) / b, 1) : "-";
}

std::string context(const std::string& what, const std::string& command) {
  return what + " `" + command + "` on " + slosh::bench::cpu_model() + ", " +
         std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores, 1-min load " +
         slosh::bench::load_average() + " at the end.\n\n";
}

std::string stage_cells(const Result& r) {
  return Bench::fmt(r.ms_per_step("neighbours"), 2) + " | " +
         Bench::fmt(r.ms_per_step("explicit_forces"), 2) + " | " +
         Bench::fmt(r.ms_per_step("pressure"), 2) + " | " + Bench::fmt(r.ms_per_step("solid"), 2) +
         " | " + Bench::fmt(r.ms_per_step("correction"), 2) + " | " +
         Bench::fmt(1e3 * r.proc.wall_s / std::max(1L, r.steps), 2);
}

std::string paths_section(Bench& b, const std::string& command) {
  std::string rows;
  for (double l0 : b.options().l0_mm) {
    const double window = paths_window(l0) * b.options().scale;
    // the step limit with the spacing, as the validation studies take it (1 ms at 2 mm blows up)
    std::vector<std::string> base = {"resolution.l0=" + Bench::fmt(l0 / 1000, 4),
                                     "time.end=" + Bench::fmt(window, 4)};
    if (l0 < 4) base.push_back("time.dt_max=" + Bench::fmt(1e-3 * l0 / 4, 6));
    for (int threads : {1, 2}) {
      std::vector<std::string> today = base;
      today.insert(today.end(), kTodayPaths.begin(), kTodayPaths.end());
      const std::string tag = Bench::fmt(l0, 1) + "mm-" + std::to_string(threads) + "t";
      std::vector<std::string> amg = base;
      amg.push_back(kAmg);
      const Result old = b.run("paths-" + tag + "-today", "scenes/baffle_les.json", today, threads);
      const Result dflt =
          b.run("paths-" + tag + "-default", "scenes/baffle_les.json", base, threads);
      const Result with_amg =
          b.run("paths-" + tag + "-amg", "scenes/baffle_les.json", amg, threads);
      for (const Result* r : {&old, &dflt, &with_amg}) {
        const Result& now = *r;
        const bool is_new = r != &old;
        rows += "| " + Bench::fmt(l0, 1) + " | " +
                (r == &old    ? "today"
                 : r == &dflt ? "default"
                              : "default + AMG") +
                " | " + std::to_string(threads) + " | " + Bench::fmt(window, 3) + " | " +
                Bench::fmt(r->particles, 0) + " | " + std::to_string(r->steps) + " | " +
                Bench::fmt(r->wall_per_simulated(), 1) + " | " +
                Bench::fmt(r->mega_particle_steps_per_s(), 3) + " | " + stage_cells(*r) + " | " +
                Bench::fmt(r->proc.peak_mb, 0) + " | " +
                (is_new ? Bench::fmt(now.proc.wall_s / old.proc.wall_s, 3) : "1") + " | " +
                Bench::fmt(1e3 * half_range(r->probes.tip), 3) + " | " +
                (is_new ? percent(half_range(now.probes.tip), half_range(old.probes.tip)) : "") +
                " | " + Bench::fmt(1e3 * max_of(r->probes.wave), 2) + " | " +
                (is_new ? percent(max_of(now.probes.wave), max_of(old.probes.wave)) : "") + " |\n";
      }
    }
  }
  return context("Written by bench/speed_bench.cpp:", command) +
         "`scenes/baffle_les.json` from rest over the window at each spacing, rendering off; "
         "\"today\" adds `--set " +
         kTodayPaths[0] + " --set " + kTodayPaths[1] +
         "` (explicit solid sub-steps, Eigen's ICCG), \"default\" runs the scene as it is "
         "(implicit solid, the auto pressure solver: MIC(0)-CG below 10,000 particles, AMG-CG from "
         "there), \"default + AMG\" adds `--set " +
         kAmg +
         "`; the rows of a spacing one after the other on the same "
         "binary; below 4 mm time.dt_max scales with l0 (0.5 ms at 2 mm). Particles: fluid + wall "
         "+ "
         "dummy (the "
         "PPE's and the lists' particles). ms per step by stage (run.json timing.stages_s), the "
         "step's total from the process's wall time; peak memory from the operating system; "
         "tip half range and the largest wave_right over the window, and the default's "
         "difference from today's in %.\n\n"
         "| l0 (mm) | paths | threads | window (s) | particles | steps | wall s per simulated s "
         "| M particle-steps/s | neighbours ms | explicit ms | pressure ms | solid ms | collision "
         "ms | step ms | peak MB | wall / today's | tip half range (mm) | change (%) | max "
         "wave_right (mm) | change (%) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n" +
         rows;
}

// the simulated window (s) of the pressure section, the same at every spacing: the solve's cost
// follows the flow (the warm start is best near rest), so only the same window compares spacings
constexpr double kPressureWindow = 0.03;

// the pressure solvers side by side at each spacing: rounds of (Eigen's ICCG, MIC(0)-CG, AMG-CG)
// one after the other, so each ratio pairs runs a few seconds apart on a shared machine
std::string pressure_section(Bench& b, const std::string& command) {
  constexpr int kRounds = 2;
  const std::vector<std::pair<std::string, std::string>> solvers = {
      {"ICCG (Eigen)", kIccg}, {"MIC(0)-CG", kMic}, {"AMG-CG", kAmg}};
  std::map<std::string, double> coarsest_per_particle;
  std::string rows;
  for (double l0 : b.options().l0_mm) {
    const double window = kPressureWindow * b.options().scale;
    std::vector<std::string> base = {"resolution.l0=" + Bench::fmt(l0 / 1000, 4),
                                     "time.end=" + Bench::fmt(window, 4)};
    if (l0 < 4) base.push_back("time.dt_max=" + Bench::fmt(1e-3 * l0 / 4, 6));
    std::vector<std::vector<Result>> runs(solvers.size());
    for (int round = 0; round < kRounds; ++round)
      for (std::size_t k = 0; k < solvers.size(); ++k) {
        std::vector<std::string> sets = base;
        sets.push_back(solvers[k].second);
        runs[k].push_back(b.run("pressure-" + Bench::fmt(l0, 1) + "mm-" +
                                    solvers[k].second.substr(16) + "-" + std::to_string(round),
                                "scenes/baffle_les.json", sets, 1));
      }
    for (std::size_t k = 0; k < solvers.size(); ++k) {
      double best = INFINITY, lo = INFINITY, hi = -INFINITY;
      for (int round = 0; round < kRounds; ++round) {
        const double ms = runs[k][round].ms_per_step("pressure");
        best = std::min(best, ms);
        const double ratio = ms / runs[0][round].ms_per_step("pressure");
        lo = std::min(lo, ratio);
        hi = std::max(hi, ratio);
      }
      const Result& r = runs[k][0];
      const double per_particle = 1e3 * best / r.particles;  // microseconds
      if (!coarsest_per_particle.count(solvers[k].first))
        coarsest_per_particle[solvers[k].first] = per_particle;
      rows += "| " + Bench::fmt(l0, 1) + " | " + solvers[k].first + " | " + Bench::fmt(window, 3) +
              " | " + Bench::fmt(r.particles, 0) + " | " + std::to_string(r.steps) + " | " +
              Bench::fmt(static_cast<double>(r.pressure_iterations) / r.steps, 1) + " | " +
              Bench::fmt(best, 2) + " | " + Bench::fmt(lo, 3) +
              (kRounds > 1 ? " - " + Bench::fmt(hi, 3) : "") + " | " + Bench::fmt(per_particle, 3) +
              " | " + Bench::fmt(per_particle / coarsest_per_particle[solvers[k].first], 2) +
              " |\n";
    }
  }
  return context("Written by bench/speed_bench.cpp:", command) +
         "`scenes/baffle_les.json` from rest over the same window at each spacing, one thread, "
         "rendering off, `--set pressure.solver=cg | mic | amg`, in " +
         std::to_string(kRounds) +
         " rounds of the three one after the other; below 4 mm time.dt_max scales with l0. "
         "Pressure ms: run.json's pressure stage per step (number density, assembly, solve, "
         "velocity correction), the lower of the rounds; the ratio to ICCG's of the same round "
         "(the rounds' range); per particle: over fluid + wall + dummy particles, and against "
         "the same solver's at the first spacing; CG iterations: run.json's pressure_iterations "
         "per step. The MIC(0) factor and the AMG hierarchy are built for every 10th matrix "
         "(pressure.preconditioner_interval) and reused for those between.\n\n"
         "| l0 (mm) | pressure solver | window (s) | particles | steps | CG iterations per step | "
         "pressure ms | / ICCG's | us per particle | / first spacing's |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n" +
         rows;
}

std::string step_section(Bench& b, const std::string& command) {
  const double window = 0.3 * b.options().scale;
  const std::vector<std::string> base = {"time.end=" + Bench::fmt(window, 4)};
  std::vector<std::string> fixed = base;
  fixed.push_back("time.fixed_dt=3e-5");
  const Result adaptive = b.run("step-adaptive", "scenes/baffle_les.json", base, 2);
  const Result paper = b.run("step-fixed-3e-5", "scenes/baffle_les.json", fixed, 2);
  std::string rows;
  for (const Result* r : {&adaptive, &paper})
    rows +=
        "| " + std::string(r == &paper ? "fixed 3e-5 s" : "adaptive") + " | " +
        std::to_string(r->steps) + " | " + Bench::fmt(r->wall_per_simulated(), 1) + " | " +
        stage_cells(*r) + " | " + Bench::fmt(r->proc.wall_s / adaptive.proc.wall_s, 2) + " | " +
        Bench::fmt(1e3 * half_range(r->probes.tip), 3) + " | " +
        (r == &paper ? Bench::fmt(1e3 * max_difference(paper.probes, adaptive.probes), 3) : "") +
        " |\n";
  return context("Written by bench/speed_bench.cpp:", command) +
         "`scenes/baffle_les.json` at l0 = 4 mm from rest to t = " + Bench::fmt(window, 2) +
         " s on 2 threads, rendering off: the paper's fixed step against the adaptive one "
         "(Courant 0.2, at most 1 ms). Tip difference: the largest |tip_dx| difference at the "
         "common probe times.\n\n"
         "| step | steps | wall s per simulated s | neighbours ms | explicit ms | pressure ms | "
         "solid ms | collision ms | step ms | wall / adaptive's | tip half range (mm) | max "
         "tip difference (mm) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n" +
         rows;
}

// the CG tolerance by its effect on the probes: the default ICCG at 1e-10, 1e-8 and 1e-6 against
// ICCG at 1e-10, beside AMG-CG at 1e-10 (two solvers at the same tolerance: the round-off floor)
std::string tolerance_section(Bench& b, const std::string& command) {
  const double window = 2.0 * b.options().scale;
  const std::string end = "time.end=" + Bench::fmt(window, 4);
  std::vector<Result> runs;
  const std::vector<std::string> tolerances = {"1e-10", "1e-8", "1e-6"};
  for (const auto& tol : tolerances)
    runs.push_back(b.run("tolerance-iccg-" + tol, "scenes/baffle_les.json",
                         {end, kIccg, "pressure.cg_tolerance=" + tol}, 1));
  const Result amg = b.run("tolerance-amg-1e-10", "scenes/baffle_les.json", {end, kAmg}, 1);
  const Result& ref = runs.front();
  std::string rows;
  auto row = [&](const std::string& label, const Result& r) {
    rows += "| " + label + " | " + std::to_string(r.steps) + " | " +
            Bench::fmt(r.ms_per_step("pressure"), 2) + " | " +
            Bench::fmt(r.ms_per_step("pressure") / ref.ms_per_step("pressure"), 3) + " | " +
            Bench::fmt(1e3 * half_range(r.probes.tip), 3) + " | " +
            Bench::fmt(rms_difference_percent(r.probes.tip, ref.probes.tip), 2) + " | " +
            Bench::fmt(rms_difference_percent(r.probes.wave, ref.probes.wave), 2) + " | " +
            Bench::fmt(rms_difference_percent(r.probes.p_right, ref.probes.p_right), 2) + " |\n";
  };
  for (std::size_t k = 0; k < runs.size(); ++k) row("ICCG " + tolerances[k], runs[k]);
  row("AMG-CG 1e-10", amg);
  return context("Written by bench/speed_bench.cpp:", command) +
         "`scenes/baffle_les.json` at l0 = 4 mm from rest to t = " + Bench::fmt(window, 2) +
         " s on one thread, rendering off, one run after the other: the CG tolerance's effect on "
         "the probes, as the root mean square of each probe's difference from ICCG at 1e-10 "
         "over the probe rows, in % of that run's range. AMG-CG at 1e-10 is another solver at "
         "the same tolerance: its difference is what round-off alone does to these probes.\n\n"
         "| solver, tolerance | steps | pressure ms | pressure / 1e-10's | tip half range (mm) | "
         "tip_dx rms diff (%) | wave_right rms diff (%) | p_right rms diff (%) |\n"
         "|---|---|---|---|---|---|---|---|\n" +
         rows;
}

std::string dambreak_section(Bench& b, const std::string& command) {
  const double window = 0.2 * b.options().scale;
  const std::vector<std::string> base = {"resolution.l0=0.002", "time.fixed_dt=1e-4",
                                         "time.end=" + Bench::fmt(window, 4)};
  std::vector<std::string> iccg = base, amg = base;
  iccg.push_back(kIccg);
  amg.push_back(kAmg);
  const Result old = b.run("dambreak-iccg", "scenes/dam_break.json", iccg, 1);
  const Result now = b.run("dambreak-amg", "scenes/dam_break.json", amg, 1);
  std::string rows;
  for (const Result* r : {&old, &now})
    rows += "| " + std::string(r == &now ? "AMG-CG" : "ICCG") + " | " +
            Bench::fmt(r->particles, 0) + " | " + std::to_string(r->steps) + " | " +
            Bench::fmt(r->mega_particle_steps_per_s(), 3) + " | " + stage_cells(*r) + " | " +
            Bench::fmt(r->proc.peak_mb, 0) + " | " +
            Bench::fmt(r->proc.wall_s / old.proc.wall_s, 3) + " |\n";
  return context("Written by bench/speed_bench.cpp:", command) +
         "`scenes/dam_break.json` at l0 = 2 mm, fixed dt = 1e-4 s, to t = " +
         Bench::fmt(window, 2) +
         " s on one thread, rendering off: particle-steps per second, to compare with other "
         "MPS codes (fluid only; particles: fluid + wall + dummy).\n\n"
         "| pressure solver | particles | steps | M particle-steps/s | neighbours ms | explicit "
         "ms | pressure ms | solid ms | collision ms | step ms | peak MB | wall / ICCG's |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|\n" +
         rows;
}

std::string busy_section(Bench& b, const std::string& command) {
  const double window = 0.5 * b.options().scale;
  const std::vector<std::string> base = {"time.end=" + Bench::fmt(window, 4)};
  std::string rows;
  struct Case {
    std::string label;
    int threads;
    std::vector<std::string> env;
  };
  const std::vector<Case> cases = {
      {"1", 1, {}},
      {"2", 2, {}},
      {"2, no spin (OMP_WAIT_POLICY=passive)", 2, {"OMP_WAIT_POLICY=passive"}},
      {"2, libgomp's own spin (GOMP_SPINCOUNT=300000)", 2, {"GOMP_SPINCOUNT=300000"}},
      {"default", 0, {}}};
  for (const Case& c : cases) {
    const int threads = c.threads;
    const std::string t = std::to_string(&c - cases.data());
    const Result quiet =
        b.run("busy-quiet-" + t, "scenes/baffle_les.json", base, threads, false, c.env);
    // the other job: a two-thread run of the same scene, long enough to outlast the measured one
    const fs::path other = fs::path(b.options().out) / "busy-other";
    fs::remove_all(other);
    fs::create_directories(other);
    const pid_t pid = fork();
    if (pid == 0) {
      const int fd = ::open((other / "slosh.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
      const std::string scene = std::string(SLOSH_SOURCE_DIR) + "/scenes/baffle_les.json";
      execl(b.options().slosh.c_str(), b.options().slosh.c_str(), "run", scene.c_str(), "--out",
            other.c_str(), "--no-render", "--threads", "2", "--checkpoint-every", "0", "--set",
            "time.end=1000", static_cast<char*>(nullptr));
      _exit(127);
    }
    sleep(2);  // let it get past its set-up
    const Result busy =
        b.run("busy-loaded-" + t, "scenes/baffle_les.json", base, threads, false, c.env);
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
    rows += "| " + c.label + " | " + Bench::fmt(quiet.proc.wall_s, 2) + " | " +
            Bench::fmt(busy.proc.wall_s, 2) + " | " +
            Bench::fmt(busy.proc.wall_s / quiet.proc.wall_s, 2) + " |\n";
  }
  return context("Written by bench/speed_bench.cpp:", command) +
         "`scenes/baffle_les.json` at l0 = 4 mm from rest to t = " + Bench::fmt(window, 2) +
         " s, rendering off, once on a quiet machine and once while another `slosh run` of the "
         "same scene on two threads keeps both cores busy. Threads wait at barriers as slosh "
         "sets it (a brief spin, GOMP_SPINCOUNT=1000) unless the row says otherwise; "
         "\"default\": no --threads (slosh picks the free cores).\n\n"
         "| threads | quiet wall s | busy wall s | busy / quiet |\n|---|---|---|---|\n" +
         rows;
}

std::string demo_section(Bench& b, const std::string& command) {
  std::vector<std::string> sets;
  if (b.options().scale != 1) sets.push_back("time.end=" + Bench::fmt(6 * b.options().scale, 3));
  const Result demo = b.run("demo", "scenes/baffle_les.json", sets, 0, true);
  // the same run without frames: the whole scene's own pace, later cycles included (the paths
  // rows time the first half second from rest, where the steps are cheaper and longer)
  const Result bare = b.run("demo-no-render", "scenes/baffle_les.json", sets, 0, false);
  auto ms = [](const Result& r, const char* stage) { return Bench::fmt(r.ms_per_step(stage), 2); };
  auto row = [&](const std::string& what, const Result& r) {
    return "| " + what + " | " + Bench::fmt(r.simulated_s, 2) + " | " + std::to_string(r.steps) +
           " | " + Bench::fmt(r.proc.wall_s, 1) + " | " + Bench::fmt(r.wall_per_simulated(), 1) +
           " | " + ms(r, "pressure") + " | " + ms(r, "neighbours") + " | " + ms(r, "solid") +
           " | " + Bench::fmt(r.proc.peak_mb, 0) + " |\n";
  };
  return context("Written by bench/speed_bench.cpp:", command) +
         "The demo of `bash scripts/demo.sh` once built: `slosh run scenes/baffle_les.json` (" +
         Bench::fmt(6 * b.options().scale, 1) + " s of its 6 s" +
         " at l0 = 4 mm), default threads, with frames and video and with `--no-render`; stage "
         "ms per step from run.json.\n\n"
         "| run | simulated s | steps | wall s (whole process) | wall s per simulated s | "
         "pressure ms | neighbours ms | solid ms | peak MB |\n"
         "|---|---|---|---|---|---|---|---|---|\n" +
         row("frames and video", demo) + row("rendering off", bare);
}

const char* kUsage =
    "usage: slosh_speed_bench [--only SECTION ...] [--l0 MM ...] [--scale F] [--slosh PATH] "
    "[--out DIR] [--no-write]\n"
    "  --only S     run only these sections: paths pressure step tolerance dambreak busy demo "
    "(default: all)\n"
    "  --l0 MM      spacings of the paths and pressure sections in mm (default 4 2 1)\n"
    "  --scale F    multiply every simulated window by F (default 1; small for a smoke run)\n"
    "  --slosh P    the slosh binary (default: the one built with this driver)\n"
    "  --out DIR    where the runs go (default /tmp/slosh_speed_bench)\n"
    "  --no-write   print the tables only; otherwise they replace BENCHMARKS.md's speed-* "
    "sections\n";

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const std::set<std::string> sections = {"paths",    "pressure", "step", "tolerance",
                                          "dambreak", "busy",     "demo"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0) return std::nullopt;
      return std::string(argv[++i]);
    };
    auto bad = [&](const std::string& why) {
      std::cerr << "slosh_speed_bench: " << why << "\n" << kUsage;
      return 2;
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--no-write") {
      o.write = false;
    } else if (a == "--only" || a == "--l0") {
      const bool only = a == "--only";
      if (only)
        o.only.clear();
      else
        o.l0_mm.clear();
      for (auto v = value(); v; v = value()) {
        if (only) {
          if (!sections.count(*v)) return bad("unknown section '" + *v + "'");
          o.only.insert(*v);
        } else {
          char* end = nullptr;
          const double mm = std::strtod(v->c_str(), &end);
          if (*end || !(mm > 0 && mm < 100))
            return bad("--l0 takes spacings in mm, not '" + *v + "'");
          o.l0_mm.push_back(mm);
        }
      }
      if (only ? o.only.empty() : o.l0_mm.empty()) return bad(a + " needs a value");
    } else if (a == "--scale" || a == "--slosh" || a == "--out") {
      const auto v = value();
      if (!v) return bad(a + " needs a value");
      if (a == "--scale") {
        char* end = nullptr;
        o.scale = std::strtod(v->c_str(), &end);
        if (*end || !(o.scale > 0 && o.scale <= 100))
          return bad("--scale takes a number in (0, 100]");
      } else if (a == "--slosh") {
        o.slosh = *v;
      } else {
        o.out = *v;
      }
    } else {
      return bad("unknown argument '" + a + "'");
    }
  }
  if (o.only.empty()) o.only = sections;
  if (access(o.slosh.c_str(), X_OK) != 0) {
    std::cerr << "slosh_speed_bench: no slosh binary at " << o.slosh << " (build it, or --slosh)\n";
    return 2;
  }
  const std::string command = slosh::bench::command_line("slosh_speed_bench", argc, argv);
  Bench b(o);
  struct Section {
    const char* key;
    const char* heading;
    std::string (*make)(Bench&, const std::string&);
  };
  const Section all[] = {
      {"paths", "## Whole runs: today's paths against the defaults (speed-paths)", paths_section},
      {"pressure", "## The pressure solvers side by side (speed-pressure)", pressure_section},
      {"step", "## Whole runs: the paper's fixed step against the adaptive one (speed-step)",
       step_section},
      {"tolerance", "## The CG tolerance against the probes (speed-tolerance)", tolerance_section},
      {"dambreak", "## Whole runs: the dam break, fluid only (speed-dambreak)", dambreak_section},
      {"busy", "## Whole runs on a busy machine (speed-busy)", busy_section},
      {"demo", "## The demo (speed-demo)", demo_section},
  };
  for (const Section& s : all) {
    if (!o.only.count(s.key)) continue;
    const std::string body = s.make(b, command);
    std::cout << s.heading << "\n\n" << body << "\n";
    if (o.write)
      slosh::bench::write_marked_section(o.markdown, std::string("speed-") + s.key, s.heading,
                                         body);
  }
  for (const auto& f : b.failures()) std::cerr << "slosh_speed_bench: run failed: " << f << "\n";
  return b.failures().empty() ? 0 : 1;
}
