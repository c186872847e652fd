// The coupled studies of VALIDATION.md 9-13 and the dam break of VALIDATION.md 2 on the real scene
// files, each written as a table into VALIDATION.md at the repository root (between
// <!-- study-NAME:begin/end --> markers) as soon as it finishes, with the command that made it.
// Long: minutes per coupled run at l0 = 4 mm; the dam-break runs take seconds.
//   slosh_validation_table --study baffle|les|ppe|convergence|image|causes|load|damage|dambreak|all
//                          [--end S] [--start S] [--dt LIST] [--l0 LIST] [--jobs N]
//                          [--threads N] [--out FILE]
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "app/scene_study.h"
#include "bench/markdown_section.h"
#ifdef SLOSH_WITH_RENDER
#include "render/comparison_plots.h"
#endif

namespace {

using slosh::app::measure;
using slosh::app::run_study;
using slosh::app::StudyMeasures;
using slosh::app::StudyRun;

struct Options {
  double end = 7.0, start = 2.8;
  double ppe_dt = 2e-4, ppe_end = 1.0;  // s: the fixed-step pair of the ppe study
  std::vector<std::string> dts{"adaptive", "5e-4", "2.5e-4"};
  std::vector<double> l0s{0.004, 0.002};
  int jobs = 1;         // convergence: runs at a time
  std::string section;  // convergence: a table of its own, "convergence-SECTION"
  std::string out = std::string(SLOSH_SOURCE_DIR) + "/VALIDATION.md";
  double option_l0 = 0.00365;  // dambreak: the spacing of the model-option rows (m)
  std::string plot = std::string(SLOSH_SOURCE_DIR) + "/media/dam_break_front.png";  // dambreak
  std::vector<std::string> sets;  // --set overrides for every run (after each run's own)
  std::string series;       // a directory for each run's per-step tip_dx, wave_right, p_right (CSV)
  std::string checkpoints;  // a directory for each run's checkpoint (resumed when found)
  bool reuse_series = false;  // a run whose series file is complete is read back, not rerun
  std::string convergence_plot =
      std::string(SLOSH_SOURCE_DIR) + "/media/convergence_spacing.png";  // convergence
  std::string command;
};

std::string scene(const std::string& file) {
  return std::string(SLOSH_SOURCE_DIR) + "/scenes/" + file;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// a run's files in DIR: its label with every character but letters, digits and '.' as '_'
std::string run_file(const std::string& dir, const std::string& label, const std::string& ext) {
  std::string name;
  for (char c : label) name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '_';
  std::filesystem::create_directories(dir);
  return dir + "/" + name + ext;
}

// the samples behind a table row, so other measures can be taken later without rerunning;
// rewritten at each progress report, so a run that is stopped keeps its samples up to there
void write_series(const std::string& dir, const std::string& label, const StudyRun& r,
                  bool finished) {
  const std::string path = run_file(dir, label, ".csv");
  std::ofstream f(path);
  f << "# " << label << "\nt,tip_dx,wave_right,p_right\n";
  f.precision(9);
  for (std::size_t k = 0; k < r.wave_right.t.size(); ++k) {
    f << r.wave_right.t[k] << ",";
    if (k < r.tip_dx.y.size()) f << r.tip_dx.y[k];  // empty without a solid
    f << "," << r.wave_right.y[k] << "," << r.p_right.y[k] << "\n";
  }
  // a finished run says so: --reuse-series reads back only such files
  if (finished)
    f << "# done: steps " << r.steps << ", wall " << r.wall_s << " s, simulated " << r.simulated_s
      << " s" << (r.failure.empty() ? "" : ", failed: " + r.failure) << "\n";
  if (!f) std::cerr << "\nslosh_validation_table: could not write " << path << "\n";
}

// A finished run's series file (write_series) back as the run; false when there is none or the
// run had not finished. The scene gives what the file does not keep (the roll's frequency).
bool read_series(const std::string& dir, const std::string& label, const std::string& file,
                 const std::vector<std::string>& sets, StudyRun& r) {
  std::ifstream f(run_file(dir, label, ".csv"));
  std::string line;
  if (!f || !std::getline(f, line) || line != "# " + label) return false;
  StudyRun out;
  bool done = false;
  while (std::getline(f, line)) {
    if (line.rfind("# done: ", 0) == 0) {
      char failed[512] = "";
      done = std::sscanf(line.c_str(),
                         "# done: steps %ld, wall %lf s, simulated %lf s, failed: %511[^\n]",
                         &out.steps, &out.wall_s, &out.simulated_s, failed) >= 3;
      out.failure = failed;
      continue;
    }
    double t, tip, wave, p;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &tip, &wave, &p) == 4) {
      out.tip_dx.add(t, tip);
      out.wave_right.add(t, wave);
      out.p_right.add(t, p);
    } else if (std::sscanf(line.c_str(), "%lf,,%lf,%lf", &t, &wave, &p) == 3) {
      out.wave_right.add(t, wave);
      out.p_right.add(t, p);
    }
  }
  if (!done) return false;
  const slosh::SceneDesc desc = slosh::app::load_scene(scene(file), sets).desc;
  if (desc.roll_period > 0) out.excitation_hz = 1 / desc.roll_period;
  out.label = label;
  r = std::move(out);
  return true;
}

StudyRun run(const std::string& file, std::vector<std::string> sets, const Options& o) {
  sets.push_back("time.end=" + fmt("%g", o.end));
  sets.insert(sets.end(), o.sets.begin(), o.sets.end());
  std::string label = "scenes/" + file;
  for (const auto& set : sets) label += " --set " + set;
  // one insertion per line: with --jobs > 1 the runs report from their own threads
  if (o.reuse_series && !o.series.empty()) {
    StudyRun done;
    if (read_series(o.series, label, file, sets, done)) {
      std::cerr << "read back " + label + " from " + run_file(o.series, label, ".csv") + "\n";
      return done;
    }
  }
  std::cerr << "running " + label + "\n";
  const std::string ck = o.checkpoints.empty() ? "" : run_file(o.checkpoints, label, ".ckpt");
  if (!ck.empty() && std::filesystem::exists(ck))
    std::cerr << "  " + label + ": resuming from " + ck + "\n";
  StudyRun r = run_study(
      scene(file), sets,
      [&](const StudyRun& so_far, double t_end) {
        if (!o.series.empty()) write_series(o.series, label, so_far, false);
        std::cerr << "  " + label + ": t = " + fmt("%.2f", so_far.simulated_s) + " of " +
                         fmt("%g", t_end) + " s after " + fmt("%.0f", so_far.wall_s / 60) +
                         " min\n";
      },
      300, ck);
  if (r.resumed_from_s >= 0)
    std::cerr << "  " + label + ": resumed at t = " + fmt("%.4f", r.resumed_from_s) + " s\n";
  r.label = label;
  if (!o.series.empty()) write_series(o.series, label, r, true);
  std::cerr << "done " + label + ": " + std::to_string(r.steps) + " steps, " +
                   fmt("%.0f", r.wall_s) + " s" +
                   (r.failure.empty() ? "" : "; FAILED: " + r.failure) + "\n";
  return r;
}

std::string status(const StudyRun& r) {
  return r.failure.empty() ? "ok" : "failed at t = " + fmt("%.3f", r.simulated_s) + " s";
}

// start < 0: the study has no time-series measures
std::string header(const Options& o, const std::string& what, double start) {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  std::ostringstream s;
  s << what << "\n\nMade by `" << o.command << "` on " << date << ", "
    << (o.jobs > 1 ? 1 : omp_get_max_threads()) << " OpenMP threads; runs of " << o.end << " s";
  if (start >= 0)
    s << ", measures from t = " << start
      << " s on (every step sampled; amplitude = half the peak-to-peak range; at the forcing = "
         "amplitude of the least-squares fit of a sine at the roll's frequency; per period = half "
         "the range within each whole roll period, averaged; peak = largest "
         "Fourier peak of tip_dx in 0.2-5 Hz, n/a over less than two roll periods; period = mean "
         "interval between the tip's crossings of its mean, up and down, each counted once the "
         "tip is a fifth of its half range past it; noise = rms "
         "of p_right minus its 50 ms moving average)";
  s << ".\n\n";
  return s.str();
}

// one table row per run: the columns most studies share
std::string row(const std::string& name, const StudyRun& r, const StudyMeasures& m) {
  std::ostringstream s;
  s << "| " << name << " | " << fmt("%.2f", 1e3 * m.tip_amplitude) << " | "
    << fmt("%.2f", 1e3 * m.tip_forced_amplitude) << " | "
    << fmt("%.2f", 1e3 * m.tip_period_amplitude) << " | " << fmt("%.2f", 1e3 * m.tip_mean) << " | "
    << (std::isnan(m.tip_peak_hz) ? std::string("n/a") : fmt("%.3f", m.tip_peak_hz)) << " | "
    << (std::isnan(m.tip_period_s) ? std::string("n/a") : fmt("%.3f", m.tip_period_s)) << " | "
    << fmt("%.2f", 1e3 * m.wave_right_max) << " | " << fmt("%.1f", m.p_right_max) << " | "
    << fmt("%.2f", m.p_right_noise) << " | " << r.steps << " | " << fmt("%.0f", r.wall_s) << " | "
    << status(r) << " |\n";
  return s.str();
}
const char* kRowHead =
    "| run | tip amplitude (mm) | tip at the forcing (mm) | tip per period (mm) | tip mean (mm) | "
    "tip peak (Hz) | tip period (s) | max wave_right (mm) | max p_right (Pa) | "
    "p_right noise (Pa) | steps | wall (s) | status |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

double change(double a, double b) {
  return b != 0 ? 100 * (a / b - 1) : NAN;
}

void write(const Options& o, const std::string& name, const std::string& heading,
           const std::string& body) {
  slosh::bench::write_marked_section(o.out, "study-" + name, heading, body);
  std::cout << body << std::flush;
}

// two scenes side by side: the table, then `compare` says what differs
void pair_study(
    const Options& o, const std::string& name, const std::string& heading, const std::string& what,
    const std::string& file_a, const std::string& file_b,
    const std::function<std::string(const StudyMeasures&, const StudyMeasures&)>& compare) {
  const StudyRun ra = run(file_a, {}, o), rb = run(file_b, {}, o);
  const StudyMeasures a = measure(ra, o.start), b = measure(rb, o.start);
  std::ostringstream s;
  s << header(o, what, o.start) << kRowHead << row(ra.label, ra, a) << row(rb.label, rb, b) << "\n"
    << compare(a, b) << "\n";
  write(o, name, heading, s.str());
}

void baffle_study(const Options& o) {
  pair_study(
      o, "baffle", "## With and without the baffle (VALIDATION.md 9, 11)",
      "VALIDATION.md 9 and 11: the benchmark (laminar, improved PPE) with and without the baffle.",
      "baffle_laminar.json", "no_baffle.json", [](const StudyMeasures& a, const StudyMeasures& b) {
        const std::string peak = std::isnan(a.tip_peak_hz)
                                     ? "n/a (under two roll periods)"
                                     : fmt("%+.1f", change(a.tip_peak_hz, 1 / 1.4)) + " %";
        return "Excitation 0.714 Hz: tip peak " + peak +
               ". With the baffle the right-wall wave crest is " +
               fmt("%+.0f", change(a.wave_right_max, b.wave_right_max)) +
               " % and the right-wall pressure peak " +
               fmt("%+.0f", change(a.p_right_max, b.p_right_max)) +
               " % against the run without it.";
      });
}

void les_study(const Options& o) {
  pair_study(o, "les", "## Laminar against LES (issue 4)",
             "Issue 4: laminar (MPS-VL) against Smagorinsky LES (Cs 0.12), paper Figs. 8, 9.",
             "baffle_laminar.json", "baffle_les.json",
             [](const StudyMeasures& a, const StudyMeasures& b) {
               return "LES against laminar: tip amplitude " +
                      fmt("%+.1f", change(b.tip_amplitude, a.tip_amplitude)) +
                      " %, right-wall wave crest " +
                      fmt("%+.1f", change(b.wave_right_max, a.wave_right_max)) + " %.";
             });
}

// Eq. 8's noise grows like 1/dt^2 (its source is rho/dt^2 times the density error), Eq. 34's falls
// with dt: the pair is compared at the fixed step `ppe_dt` (nearer the paper's 3e-5 s) and at the
// scenes' own adaptive step, where only the relaxed Eq. 8 runs.
void ppe_study(const Options& o) {
  const std::string dt = "time.fixed_dt=" + fmt("%g", o.ppe_dt);
  Options short_run = o;
  short_run.end = std::min(o.end, o.ppe_end);
  const StudyRun mixed = run("baffle_les.json", {dt}, short_run);
  const StudyRun original = run("baffle_les_original_ppe.json", {dt}, short_run);
  const StudyRun mixed_adaptive = run("baffle_les.json", {}, o);
  const StudyRun relaxed_adaptive =
      run("baffle_les_original_ppe.json", {"pressure.relaxation=0.2"}, o);
  const StudyRun original_adaptive = run("baffle_les_original_ppe.json", {}, o);
  // from t = 0.3 s (the PPE, not the sloshing) up to where both runs of a pair got
  auto noise = [](const StudyRun& a, const StudyRun& b) {
    const double until = std::min(a.simulated_s, b.simulated_s);
    auto one = [&](const StudyRun& r) {
      const slosh::Series p = r.p_right.after(0.3).before(until);
      return p.t.size() > 2 && p.t.back() - p.t.front() > 0.1 ? slosh::moving_average_noise(p, 0.05)
                                                              : NAN;
    };
    return std::make_tuple(one(a), one(b), until);
  };
  std::ostringstream s;
  s << header(
      o,
      "VALIDATION.md 12: the paper's original (Eq. 8, no relaxation) against its improved (Eq. 34, "
      "gamma 0.01) PPE source on the benchmark (baffle_les), at a fixed step and at the adaptive "
      "one; there also Eq. 8 with the relaxation 0.2 of Koshizuka's code.",
      0.3);
  s << kRowHead << row(mixed.label, mixed, measure(mixed, 0.3))
    << row(original.label, original, measure(original, 0.3))
    << row(mixed_adaptive.label, mixed_adaptive, measure(mixed_adaptive, 0.3))
    << row(relaxed_adaptive.label, relaxed_adaptive, measure(relaxed_adaptive, 0.3))
    << row(original_adaptive.label, original_adaptive, measure(original_adaptive, 0.3)) << "\n";
  const auto [a, b, until] = noise(mixed, original);
  s << "At dt = " << fmt("%g", o.ppe_dt) << " s, t = 0.3-" << fmt("%.2f", until)
    << " s: p_right noise Eq. 34 " << fmt("%.1f", a) << " Pa, Eq. 8 " << fmt("%.1f", b)
    << " Pa, ratio Eq. 8 / Eq. 34 " << fmt("%.1f", b / a) << " (issue 4 asks for at least 2).\n";
  const auto [c, d, until2] = noise(mixed_adaptive, relaxed_adaptive);
  s << "At the adaptive step, t = 0.3-" << fmt("%.2f", until2) << " s: Eq. 34 " << fmt("%.1f", c)
    << " Pa, Eq. 8 relaxed by 0.2 " << fmt("%.1f", d) << " Pa, ratio " << fmt("%.2f", d / c)
    << "; Eq. 8 " << status(original_adaptive) << ".\n";
  write(o, "ppe", "## Original against improved PPE (VALIDATION.md 12)", s.str());
}

// Runs the scene runs `jobs` at a time (one OpenMP thread each when more than one), starting them
// in the order `start` (the longest first keeps both cores busy to the end), and calls done(k, run)
// in order of k as soon as runs 0..k have all finished, so a partial table survives.
std::vector<StudyRun> run_concurrently(
    const std::vector<std::pair<std::string, std::vector<std::string>>>& runs,
    const std::vector<std::size_t>& start, const Options& o,
    const std::function<void(std::size_t, const StudyRun&)>& done) {
  std::vector<StudyRun> out(runs.size());
  std::vector<char> finished(runs.size(), 0);
  std::mutex m;
  std::size_t next = 0, reported = 0;
  std::exception_ptr error;
  // a new std::thread starts from OpenMP's default thread count, not main's --threads
  const int threads = o.jobs > 1 ? 1 : omp_get_max_threads();
  auto worker = [&]() {
    omp_set_num_threads(threads);
    for (;;) {
      std::size_t k;
      {
        std::lock_guard<std::mutex> lock(m);
        if (next == runs.size()) return;
        k = start[next++];
      }
      StudyRun r;
      try {
        r = run(runs[k].first, runs[k].second, o);
      } catch (...) {  // a bad override: stop handing out runs, rethrow after the join
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        next = runs.size();
        return;
      }
      std::lock_guard<std::mutex> lock(m);
      out[k] = std::move(r);
      finished[k] = 1;
      while (reported < runs.size() && finished[reported]) {
        done(reported, out[reported]);
        ++reported;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, o.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

// VALIDATION.md 10 in space: the roll's harmonic and the means of tip_dx and wave_right per
// spacing, the change between the two finest and, from the three finest, the observed order and
// the extrapolated value (richardson)
// VALIDATION.md 10's measures of the spacing study
struct SpacingMeasure {
  const char* name;
  const char* short_name;  // the plot's legend
  double StudyMeasures::*value;
  bool amplitude;  // a relative change means something (the means sit near zero)
};
const SpacingMeasure kSpacingMeasures[] = {
    {"tip at the roll's frequency", "tip_dx harmonic", &StudyMeasures::tip_forced_amplitude, true},
    {"tip mean", "tip_dx mean", &StudyMeasures::tip_mean, false},
    {"wave_right at the roll's frequency", "wave_right harmonic",
     &StudyMeasures::wave_forced_amplitude, true},
    {"wave_right mean", "wave_right mean", &StudyMeasures::wave_right_mean, false}};

std::string spacing_table(const std::vector<double>& l0s, const std::vector<std::size_t>& rows,
                          const std::vector<StudyMeasures>& ms, const std::vector<StudyRun>& runs) {
  const auto& measures = kSpacingMeasures;
  std::ostringstream s;
  s << "\nSpacing (VALIDATION.md 10): the roll's harmonic and the means, in mm.\n\n| l0 (mm) |";
  for (const auto& m : measures) s << " " << m.name << " |";
  s << " steps | wall (s) | status |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& m = ms[rows[k]];
    s << "| " << fmt("%g", 1e3 * l0s[k]) << " |";
    for (const auto& q : measures) s << " " << fmt("%.3f", 1e3 * (m.*q.value)) << " |";
    s << " " << runs[rows[k]].steps << " | " << fmt("%.0f", runs[rows[k]].wall_s) << " | "
      << status(runs[rows[k]]) << " |\n";
  }
  const std::size_t n = rows.size();
  const auto& coarse = ms[rows[n - 2]];
  const auto& fine = ms[rows[n - 1]];
  s << "\nBetween the two finest (" << fmt("%g", 1e3 * l0s[n - 2]) << " against "
    << fmt("%g", 1e3 * l0s[n - 1]) << " mm; VALIDATION.md 10 asks for agreement within 5 %): ";
  for (std::size_t q = 0; q < std::size(measures); ++q) {
    const auto& m = measures[q];
    const double a = coarse.*m.value, b = fine.*m.value;
    s << m.name << " " << fmt("%+.3f", 1e3 * (a - b)) << " mm";
    if (m.amplitude) s << " (" << fmt("%+.1f", change(a, b)) << " %)";
    s << (q + 1 < std::size(measures) ? "; " : ".\n");
  }
  if (n >= 3) {
    const double h[3] = {l0s[n - 3], l0s[n - 2], l0s[n - 1]};
    s << "\nFrom the three finest, f = f0 + C l0^p: ";
    for (std::size_t q = 0; q < std::size(measures); ++q) {
      const auto& m = measures[q];
      const double f[3] = {ms[rows[n - 3]].*m.value, coarse.*m.value, fine.*m.value};
      const auto e = slosh::app::richardson(h, f);
      s << m.name << " "
        << (e.converging ? "order " + fmt("%.2f", e.order) + ", extrapolated " +
                               fmt("%.3f", 1e3 * e.limit) + " mm"
                         : std::string("not monotone (no order)"))
        << (q + 1 < std::size(measures) ? "; " : ".\n");
    }
  }
  return s.str();
}

#ifdef SLOSH_WITH_RENDER
// The spacing table's measures against l0 and, where three spacings converge, the fitted
// f0 + C l0^p down to l0 = 0; returns the Markdown image line
std::string spacing_plot(const std::string& path, const std::string& heading,
                         const std::vector<double>& l0s, const std::vector<std::size_t>& rows,
                         const std::vector<StudyMeasures>& ms,
                         const std::filesystem::path& doc_dir) {
  std::vector<slosh::render::PlotLine> lines;
  const std::size_t n = rows.size();
  for (const auto& m : kSpacingMeasures) {
    slosh::render::PlotLine line{m.short_name, {}, {}};
    for (std::size_t k = 0; k < n; ++k) {
      line.x.push_back(1e3 * l0s[k]);
      line.y.push_back(1e3 * (ms[rows[k]].*m.value));
    }
    lines.push_back(std::move(line));
  }
  if (n >= 3) {
    const double h[3] = {l0s[n - 3], l0s[n - 2], l0s[n - 1]};
    for (const auto& m : kSpacingMeasures) {
      const double f[3] = {ms[rows[n - 3]].*m.value, ms[rows[n - 2]].*m.value,
                           ms[rows[n - 1]].*m.value};
      const auto e = slosh::app::richardson(h, f);
      if (!e.converging) continue;
      const double c = (f[2] - e.limit) / std::pow(h[2], e.order);
      slosh::render::PlotLine fit{std::string(m.short_name) + " fit", {}, {}};
      for (int j = 0; j <= 40; ++j) {
        const double l0 = h[0] * j / 40;
        fit.x.push_back(1e3 * l0);
        fit.y.push_back(1e3 * (e.limit + c * std::pow(l0, e.order)));
      }
      lines.push_back(std::move(fit));
    }
  }
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  slosh::render::write_line_plot(path, heading, "harmonic at the roll's frequency, and mean", "mm",
                                 "l0 (mm)", lines, 1000, 500);
  return "\n![The roll's harmonic and the means of tip_dx and wave_right against l0" +
         std::string(n >= 3 ? ", with the fits from the three finest" : "") + "](" +
         std::filesystem::relative(path, doc_dir).string() + ")\n";
}
#endif

void convergence_study(const Options& o) {
  const std::string heading =
      "## Convergence (VALIDATION.md 10)" + (o.section.empty() ? "" : ": " + o.section);
  const slosh::SceneDesc base = slosh::app::load_scene(scene("baffle_les.json")).desc;
  const double scene_l0 = base.l0, scene_dt_max = base.dt_max;
  std::vector<std::pair<std::string, std::vector<std::string>>> runs;
  std::vector<std::string> names;
  std::vector<double> cost;  // rough: steps x particles, against the adaptive run (~1 ms)
  for (const auto& dt : o.dts) {
    std::vector<std::string> sets;
    if (dt != "adaptive") sets.push_back("time.fixed_dt=" + dt);
    cost.push_back(dt == "adaptive" ? 1.0 : 1e-3 / std::stod(dt));
    runs.push_back({"baffle_les.json", sets});
    names.push_back("dt = " + dt + (dt == "adaptive" ? "" : " s") +
                    ", l0 = " + fmt("%g", 1e3 * scene_l0) + " mm");
  }
  // spacings at the adaptive step; the scene's own spacing is the dt = adaptive run above
  const bool has_adaptive = std::find(o.dts.begin(), o.dts.end(), "adaptive") != o.dts.end();
  std::vector<std::size_t> l0_rows;
  // one spacing alone is no spacing study: a time-step-only table
  for (double l0 : o.l0s.size() >= 2 ? o.l0s : std::vector<double>{}) {
    if (l0 == scene_l0 && has_adaptive) {
      l0_rows.push_back(static_cast<std::size_t>(std::find(o.dts.begin(), o.dts.end(), "adaptive") -
                                                 o.dts.begin()));
      continue;
    }
    l0_rows.push_back(runs.size());
    cost.push_back(std::pow(scene_l0 / l0, 3));
    // dt_max scales with l0: the scene's 1 ms blows up at l0 = 2 mm (t = 0.018 s), 0.5 ms runs
    runs.push_back({"baffle_les.json",
                    {"resolution.l0=" + fmt("%g", l0),
                     "time.dt_max=" + fmt("%g", scene_dt_max * l0 / scene_l0)}});
    names.push_back("l0 = " + fmt("%g", 1e3 * l0) +
                    " mm, dt_max = " + fmt("%g", scene_dt_max * l0 / scene_l0) + " s");
  }
  const std::string section = o.section.empty() ? "convergence" : "convergence-" + o.section;
  std::ostringstream s;
  s << header(
      o,
      "VALIDATION.md 10: baffle_les at several time steps (l0 = " + fmt("%g", 1e3 * scene_l0) +
          " mm) and spacings (adaptive step); the paper's steps are 2e-5 to 4e-5 s.",
      o.start);
  if (o.jobs > 1)
    s << o.jobs
      << " runs at a time, one thread each: the wall times are of runs sharing the "
         "machine.\n\n";
  s << kRowHead;
  std::vector<StudyMeasures> ms(runs.size());
  std::vector<double> roll_hz(runs.size(), 0);
  std::vector<std::size_t> order(runs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<StudyRun> runs_done(runs.size());
  run_concurrently(runs, order, o, [&](std::size_t k, const StudyRun& r) {
    ms[k] = measure(r, o.start);
    roll_hz[k] = r.excitation_hz;
    runs_done[k].steps = r.steps;
    runs_done[k].wall_s = r.wall_s;
    runs_done[k].failure = r.failure;
    s << row(names[k], r, ms[k]);
    write(o, section, heading, s.str() + "\n(running)\n");
  });
  const std::size_t dts = o.dts.size();
  // the same summary for each amplitude measure
  auto changes = [&](const char* what, double StudyMeasures::*amplitude) {
    s << "\n" << what << " change against the finest step (" << o.dts.back() << "): ";
    for (std::size_t k = 0; k < dts; ++k)
      s << o.dts[k] << " " << fmt("%+.1f", change(ms[k].*amplitude, ms[dts - 1].*amplitude)) << " %"
        << (k + 1 < dts ? ", " : "");
    if (l0_rows.size() >= 2) {
      const auto& coarse = ms[l0_rows[l0_rows.size() - 2]];
      const auto& fine = ms[l0_rows.back()];
      s << "; between the two finest spacings "
        << fmt("%+.1f", change(coarse.*amplitude, fine.*amplitude))
        << " % (l0 = " << fmt("%g", 1e3 * o.l0s[o.l0s.size() - 2]) << " against "
        << fmt("%g", 1e3 * o.l0s.back()) << " mm; VALIDATION.md 10 asks for < 5 %)";
    }
    s << ".\n";
  };
  changes("Tip amplitude", &StudyMeasures::tip_amplitude);
  changes("Tip amplitude at the forcing", &StudyMeasures::tip_forced_amplitude);
  changes("Tip amplitude per roll period", &StudyMeasures::tip_period_amplitude);
  if (l0_rows.size() >= 2) s << spacing_table(o.l0s, l0_rows, ms, runs_done);
#ifdef SLOSH_WITH_RENDER
  if (l0_rows.size() >= 2 && !o.convergence_plot.empty()) {
    s << spacing_plot(
        o.convergence_plot,
        "Spacing (VALIDATION.md 10): baffle_les over " + fmt("%g", o.start) + "-" +
            fmt("%g", o.end) + " s" +
            (l0_rows.size() >= 3 ? "; fits f = f0 + C l0^p from the three finest" : ""),
        o.l0s, l0_rows, ms, std::filesystem::path(o.out).parent_path());
  }
#endif
  s << "\nTip period against the roll's: ";
  for (std::size_t k = 0; k < runs.size(); ++k)
    s << names[k] << " "
      << (std::isnan(ms[k].tip_period_s) || !(roll_hz[k] > 0)
              ? std::string("n/a")
              : fmt("%+.1f", change(ms[k].tip_period_s, 1 / roll_hz[k])) + " %")
      << (k + 1 < runs.size() ? "; " : ".\n");
  write(o, section, heading, s.str());
}

// One run of baffle_les.json with its own overrides, and what it varies (a table column).
struct Variant {
  std::vector<std::string> sets;
  std::string what;
};

// One row per variant: the roll's harmonic and the means of tip_dx and wave_right, and where
// reference >= 0 the two harmonics against that variant's. Runs the variants in order.
void variant_study(const Options& o, const std::string& name, const std::string& heading,
                   const std::string& context, const std::string& what_head,
                   const std::vector<Variant>& variants, const std::vector<std::size_t>& order,
                   int reference) {
  std::vector<std::pair<std::string, std::vector<std::string>>> runs;
  for (const auto& v : variants) runs.push_back({"baffle_les.json", v.sets});
  const bool against = reference >= 0;
  const std::string ref_name = against ? variants[static_cast<std::size_t>(reference)].what : "";
  std::vector<StudyMeasures> ms(runs.size());
  std::vector<StudyRun> done(runs.size());
  std::size_t reported = 0;  // runs 0..reported-1 have finished (run_concurrently's order)
  auto table = [&] {
    std::ostringstream s;
    s << header(o, context, o.start) << "| run | " << what_head
      << " | tip at the roll's frequency (mm) | tip mean (mm) | wave_right at the roll's "
         "frequency (mm) | wave_right mean (mm) | "
      << (against ? "tip, wave_right harmonics against the reference (%) | " : "")
      << "steps | wall (s) | status |\n|---|---|---|---|---|---|" << (against ? "---|" : "")
      << "---|---|---|\n";
    const bool ref_done = against && static_cast<std::size_t>(reference) < reported;
    for (std::size_t k = 0; k < reported; ++k) {
      const StudyMeasures& m = ms[k];
      s << "| " << done[k].label << " | " << variants[k].what << " | "
        << fmt("%.2f", 1e3 * m.tip_forced_amplitude) << " | " << fmt("%.2f", 1e3 * m.tip_mean)
        << " | " << fmt("%.2f", 1e3 * m.wave_forced_amplitude) << " | "
        << fmt("%.2f", 1e3 * m.wave_right_mean) << " | ";
      if (against) {
        const StudyMeasures& r = ms[static_cast<std::size_t>(reference)];
        s << (static_cast<int>(k) == reference ? std::string("reference")
              : ref_done
                  ? fmt("%+.1f", change(m.tip_forced_amplitude, r.tip_forced_amplitude)) + ", " +
                        fmt("%+.1f", change(m.wave_forced_amplitude, r.wave_forced_amplitude))
                  : std::string(""))
          << " | ";
      }
      s << done[k].steps << " | " << fmt("%.0f", done[k].wall_s) << " | " << status(done[k])
        << " |\n";
    }
    if (against) s << "\nReference: " << ref_name << ".\n";
    return s.str();
  };
  run_concurrently(runs, order, o, [&](std::size_t k, const StudyRun& r) {
    ms[k] = measure(r, o.start);
    done[k] = r;
    reported = k + 1;
    write(o, name, heading, table() + "\n(running)\n");
  });
  write(o, name, heading, table());
}

// VALIDATION.md 10's spacings against the baffle's faces: at l0 = 3 mm the lattice cells the
// 4 mm baffle holds make it 6 mm thick to the fluid (particle_setup.h); the same spacing with the
// baffle 1 mm to the right makes it 3 mm thick; 4 mm is the exact image
void image_study(const Options& o) {
  const std::vector<std::string> l0_3mm{"resolution.l0=0.003", "time.dt_max=0.00075"};
  std::vector<std::string> moved = l0_3mm;
  moved.insert(moved.end(), {"solids.0.min=[0.305,0.0]", "solids.0.max=[0.309,0.0574]"});
  variant_study(o, "image", "## The baffle's image at l0 = 3 mm (VALIDATION.md 10)",
                "VALIDATION.md 10: the fluid's image of the 4 mm baffle (x = 0.304-0.308 m) at "
                "l0 = 3 mm, whose cells do not hold its faces, against l0 = 4 mm, whose cells do.",
                "the baffle as the fluid sees it",
                {{{}, "4 mm (its own)"},
                 {l0_3mm, "6 mm, x = 0.303-0.309 m"},
                 {moved, "3 mm, x = 0.306-0.309 m (the baffle at 0.305-0.309 m)"}},
                {1, 2, 0}, -1);
}

// VALIDATION.md 10 at 4 against 2 mm: what of the difference the solid's particles (4 and 8
// across at l0 / 4) and the collision distance (0.7 l0) carry, each changed alone at one spacing
void causes_study(const Options& o) {
  const std::vector<std::string> l0_2mm{"resolution.l0=0.002", "time.dt_max=0.0005"};
  std::vector<std::string> coarse_solid = l0_2mm;
  coarse_solid.push_back("solids.0.spacing_ratio=0.5");
  variant_study(
      o, "causes", "## Why 4 and 2 mm differ (VALIDATION.md 10)",
      "VALIDATION.md 10: baffle_les at l0 = 4 and 2 mm with one thing changed at a time: the "
      "solid's particles (solids.0.spacing_ratio: 4 across the 4 mm baffle at 4 mm, 8 at 2 mm) "
      "and the collision distance (collision.distance = 0.7 l0: 2.8 mm at 4 mm, 1.4 mm at 2 mm; "
      "0.35 l0 at 4 mm blows up at t = 2.0 s). The fluid sees the baffle exactly at both.",
      "what differs",
      {{{}, "4 mm: solid 4 across, collision 2.8 mm"},
       {{"solids.0.spacing_ratio=0.125"}, "4 mm, solid 8 across (as at 2 mm)"},
       {{"collision.distance=0.5"}, "4 mm, collision 2.0 mm"},
       {l0_2mm, "2 mm: solid 8 across, collision 1.4 mm"},
       {coarse_solid, "2 mm, solid 4 across (as at 4 mm)"}},
      {4, 3, 1, 2, 0}, 3);
}

// The static tip deflection of a bottom-clamped cantilever of height L (plane strain E', second
// moment t^3 / 12 per unit depth) under the net hydrostatic load of two still levels h_left >
// h_right on its two faces: sum over the load's height of q(s) s^2 (3 L - s) / (6 E' I).
double hydrostatic_tip_deflection(const slosh::SceneDesc& d) {
  const slosh::SolidDesc& b = d.solids.at(0);
  double h_left = 0, h_right = 0;
  for (const auto& blk : d.fluid_blocks) {
    if (blk.max.x() <= b.rect.min.x()) h_left = std::max(h_left, blk.max.y());
    if (blk.min.x() >= b.rect.max.x()) h_right = std::max(h_right, blk.max.y());
  }
  const double L = b.rect.max.y() - b.rect.min.y(), t = b.rect.max.x() - b.rect.min.x();
  const double ei = b.youngs_modulus / (1 - b.poisson_ratio * b.poisson_ratio) * t * t * t / 12;
  const double rho_g = d.density * d.gravity;
  const int n = 20000;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) * L / n, y = b.rect.min.y() + s;
    const double q = rho_g * (std::max(0.0, h_left - y) - std::max(0.0, h_right - y));
    sum += q * s * s * (3 * L - s) / 6 * (L / n);
  }
  return sum / ei;
}

// VALIDATION.md 10: the pressure load a baffle takes from the fluid, statically, at each spacing:
// scenes/baffle_hydrostatic.json, its tip at rest (the mean over the run's second half) against
// beam theory under the hydrostatic levels
void load_study(const Options& options) {
  Options o = options;
  o.end = 0.6;  // s: the damped baffle is at rest from about 0.3 s on
  const std::string file = "baffle_hydrostatic.json";
  // the geometry and the levels do not change with l0: one beam-theory value for every row
  const slosh::SceneDesc base = slosh::app::load_scene(scene(file)).desc;
  const slosh::Rect& b = base.solids.at(0).rect;
  const double theory = hydrostatic_tip_deflection(base);
  std::ostringstream s;
  s << header(o,
              "VALIDATION.md 10: the static load on a baffle (scenes/" + file + ": " +
                  fmt("%g", 1e3 * (b.max.x() - b.min.x())) + " x " +
                  fmt("%g", 1e3 * (b.max.y() - b.min.y())) +
                  " mm, E = " + fmt("%g", 1e-6 * base.solids.at(0).youngs_modulus) +
                  " MPa, wetted on both faces up to the lower level and on the left one above "
                  "it), its tip at rest against beam theory (plane strain).",
              -1)
    << "| l0 (mm) | baffle across the fluid's lattice | tip at rest (mm; mean over the second "
       "half) "
       "| beam theory (mm) | difference (%) | steps | wall (s) | status |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (double l0 : o.l0s) {
    // dt_max scales with l0, as in the convergence study
    const StudyRun r = run(
        file,
        {"resolution.l0=" + fmt("%g", l0), "time.dt_max=" + fmt("%g", base.dt_max * l0 / base.l0)},
        o);
    const double at_rest = slosh::mean(r.tip_dx.after(0.5 * r.simulated_s));
    s << "| " << fmt("%g", 1e3 * l0) << " | " << fmt("%.0f", (b.max.x() - b.min.x()) / l0) << " | "
      << fmt("%.3f", 1e3 * at_rest) << " | " << fmt("%.3f", 1e3 * theory) << " | "
      << fmt("%+.1f", change(at_rest, theory)) << " | " << r.steps << " | " << fmt("%.0f", r.wall_s)
      << " | " << status(r) << " |\n";
    write(o, "load", "## The static load on a baffle (VALIDATION.md 10)",
          s.str() + "\n(running)\n");
  }
  write(o, "load", "## The static load on a baffle (VALIDATION.md 10)", s.str());
}

void damage_study(const Options& o) {
  const StudyRun soft = run("baffle_damage.json", {}, o);
  const StudyRun stiff = run("baffle_les.json", {"solids.0.break_strain=0.05"}, o);
  std::ostringstream s;
  s << header(
      o,
      "VALIDATION.md 13 and issue 5: the soft breaking baffle (E = 0.5 MPa) and the paper's "
      "baffle (E = 4 MPa) with break_strain 0.05.",
      -1);
  s << "| run | first break (s) | its height above the clamp (mm) | bonds broken at the end | "
       "lowest tip_dy (mm) | deepest solid particle past a tank wall (mm) | "
       "steps | wall (s) | status |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto* r : {&soft, &stiff}) {
    const double dy =
        r->tip_dy.y.empty() ? 0 : *std::min_element(r->tip_dy.y.begin(), r->tip_dy.y.end());
    s << "| " << r->label << " | "
      << (r->first_break_t < 0 ? std::string("none") : fmt("%.3f", r->first_break_t)) << " | "
      << (r->first_break_t < 0 ? std::string("-") : fmt("%.1f", 1e3 * r->first_break_height))
      << " | " << (r->broken.y.empty() ? 0 : r->broken.y.back()) << " | " << fmt("%.1f", 1e3 * dy)
      << " | " << fmt("%.2f", 1e3 * r->solid_escape) << " | " << r->steps << " | "
      << fmt("%.0f", r->wall_s) << " | " << status(*r) << " |\n";
  }
  write(o, "damage", "## Damage (VALIDATION.md 13, issue 5)", s.str());
}

// VALIDATION.md 2 on scenes/dam_break.json: the front against the instantaneous-release VOF
// front (the criterion, 6 % up to t* = 2.5) and the Koshizuka-Oka experiment (shown), at several
// spacings, then model options at o.option_l0; the plot (o.plot, PNG) has the two finest
// spacings, the VOF front and the experiment.
void dambreak_study(const Options& o, const std::vector<double>& l0s) {
  const std::string data = std::string(SLOSH_SOURCE_DIR) + "/tests/data/";
  const auto vof = slosh::app::read_csv_columns(data + "dam_break_vof_instant_release.csv",
                                                "t_star", "z_over_L");
  const auto experiment = slosh::app::read_pairs_csv(data + "dam_break_koshizuka_oka_1996.csv");
  const double t_star_max = 2.5, tolerance = 0.06;
  const slosh::SceneDesc sc = slosh::app::load_scene(scene("dam_break.json")).desc;
  const double L = sc.fluid_blocks.at(0).max.x() - sc.fluid_blocks.at(0).min.x();
  const double t_scale = std::sqrt(2 * sc.gravity / L);  // 1/s: t* = t t_scale
  Options short_run = o;
  short_run.end = std::ceil(1e3 * 1.02 * t_star_max / t_scale) / 1e3;  // s
  std::vector<std::pair<std::string, std::vector<std::string>>> runs;
  std::vector<std::string> names;
  std::vector<double> cost;
  for (double l0 : l0s) {
    runs.push_back({"dam_break.json", {"resolution.l0=" + fmt("%g", l0)}});
    names.push_back("l0 = L/" + fmt("%.0f", L / l0));
    cost.push_back(std::pow(L / l0, 3));
  }
  const std::string fine = "resolution.l0=" + fmt("%g", o.option_l0);
  const std::string fine_name = "l0 = L/" + fmt("%.0f", L / o.option_l0);
  const std::vector<std::pair<std::string, std::string>> options{
      {"pressure.gradient_correction=false", "plain MPS gradient (Eq. 5)"},
      {"pressure.surface_offset=0", "p = 0 on surface particles"},
      {"pressure.source=density", "Eq. 8 source relaxed by 0.2"},
      {"fluid.viscosity=1e-4", "viscosity 100 x water's"},
      {"time.fixed_dt=1e-4", "fixed step 1e-4 s"},
      {"collision.distance=0.8", "collisions from 0.8 l0"},
      {"fluid.wall_slip=true", "free-slip walls"}};
  for (const auto& [set, what] : options) {
    runs.push_back({"dam_break.json", {fine, set}});
    names.push_back(fine_name + ", " + what + " (`" + set + "`)");
    cost.push_back(std::pow(L / o.option_l0, 3));
  }
  // the VOF front at the experiment's times, linearly between its rows
  auto vof_at = [&](double t_star) {
    std::size_t k = 1;
    while (k + 1 < vof.size() && vof[k].first < t_star) ++k;
    const double a = (t_star - vof[k - 1].first) / (vof[k].first - vof[k - 1].first);
    return (1 - a) * vof[k - 1].second + a * vof[k].second;
  };
  std::ostringstream s;
  s << header(short_run,
              "VALIDATION.md 2: scenes/dam_break.json, the front z/L against t* = t sqrt(2 g / L) "
              "(L = " +
                  fmt("%g", L) +
                  " m). The criterion: within 6 % of the interFoam VOF front of the same column "
                  "released at once (tests/data/dam_break_vof_instant_release.csv) up to t* = 2.5; "
                  "the Koshizuka-Oka experiment (released by lifting a gate) is shown beside it. "
                  "Largest = the largest difference from the VOF front over its " +
                  std::to_string(std::count_if(
                      vof.begin(), vof.end(),
                      [&](const auto& r) { return r.first > 0 && r.first <= t_star_max; })) +
                  " rows up to t* = 2.5; at each of the experiment's times the run's z/L with its "
                  "difference from the VOF front / from the experiment; speed = dZ/dt* over "
                  "t* = 1.5-2.5, the front's speed over sqrt(g H).",
              -1);
  if (o.jobs > 1)
    s << o.jobs
      << " runs at a time, one thread each: the wall times are of runs sharing the "
         "machine.\n\n";
  s << "| run | largest (%) | holds (6 %) |";
  std::string rule = "|---|---|---|";
  for (const auto& [t, z] : experiment)
    if (t > 0 && t <= t_star_max) {
      s << " t* " << fmt("%.2f", t) << " |";
      rule += "---|";
    }
  s << " speed | steps | wall (s) | status |\n" << rule << "---|---|---|---|\n";
  s << "| VOF (interFoam, instant release) | | |";
  for (const auto& [t, z] : experiment)
    if (t > 0 && t <= t_star_max) s << " " << fmt("%.3f", vof_at(t)) << " |";
  s << " | | | |\n| experiment (Koshizuka & Oka 1996) | | |";
  for (const auto& [t, z] : experiment)
    if (t > 0 && t <= t_star_max) s << " " << fmt("%.3f", z) << " |";
  s << " | | | |\n";
  std::vector<std::size_t> order(runs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  const std::string section = "dambreak", heading = "## Dam break (VALIDATION.md 2)";
  double speed_vof = 0;
  const std::vector<StudyRun> done =
      run_concurrently(runs, order, short_run, [&](std::size_t k, const StudyRun& r) {
        const auto against_vof = slosh::app::compare_front(r, vof, t_star_max);
        const auto against_exp = slosh::app::compare_front(r, experiment, t_star_max);
        double worst = 0;
        for (const auto& p : against_vof.points)
          if (std::abs(p.error()) > std::abs(worst)) worst = p.error();
        speed_vof = against_vof.speed_ref;
        const bool holds =
            r.failure.empty() && !against_vof.points.empty() && std::abs(worst) <= tolerance;
        s << "| " << names[k] << " | " << fmt("%+.1f", 100 * worst) << " | "
          << (holds ? "yes" : "no") << " |";
        for (const auto& p : against_exp.points)
          s << " " << fmt("%.3f", p.z) << " (" << fmt("%+.1f", 100 * (p.z / vof_at(p.t_star) - 1))
            << " / " << fmt("%+.1f", 100 * p.error()) << " %) |";
        s << " " << fmt("%.2f", against_vof.speed) << " | " << r.steps << " | "
          << fmt("%.0f", r.wall_s) << " | " << status(r) << " |\n";
        write(o, section, heading, s.str() + "\n(running)\n");
      });
  s << "\nThe VOF front's speed over the same span: " << fmt("%.2f", speed_vof)
    << " (the inviscid shallow-water front: 2). The VOF computation's own sensitivity (its "
       "header): a slip floor moves its front by at most 1.2 %, a mesh twice as coarse by at "
       "most 0.8 %.\n";
#ifdef SLOSH_WITH_RENDER
  if (!o.plot.empty() && l0s.size() >= 2) {
    std::vector<slosh::render::PlotLine> lines;
    for (std::size_t k = l0s.size() - 2; k < l0s.size(); ++k) {
      slosh::render::PlotLine line{"slosh, " + names[k], {}, {}};
      const auto& f = done[k].front_x;
      for (std::size_t j = 0; j < f.t.size(); ++j)
        if (f.t[j] * t_scale <= t_star_max) {
          line.x.push_back(f.t[j] * t_scale);
          line.y.push_back(f.y[j] / L);
        }
      lines.push_back(std::move(line));
    }
    slosh::render::PlotLine ref{"VOF (interFoam), instant release", {}, {}};
    for (const auto& [t, z] : vof)
      if (t <= t_star_max) {
        ref.x.push_back(t);
        ref.y.push_back(z);
      }
    lines.push_back(std::move(ref));
    slosh::render::PlotLine exp{"experiment (Koshizuka & Oka 1996), gate lifted", {}, {}};
    for (const auto& [t, z] : experiment)
      if (t <= t_star_max) {
        exp.x.push_back(t);
        exp.y.push_back(z);
      }
    lines.push_back(std::move(exp));
    std::filesystem::create_directories(std::filesystem::path(o.plot).parent_path());
    slosh::render::write_line_plot(o.plot, "Dam break (VALIDATION.md 2): surge front", "front z/L",
                                   "", "t* = t sqrt(2 g / L)", lines, 1000, 500);
    const std::string rel =
        std::filesystem::relative(o.plot, std::filesystem::path(o.out).parent_path()).string();
    s << "\n![The front z/L against t*: slosh at " << names[l0s.size() - 2] << " and "
      << names[l0s.size() - 1] << ", the VOF front, the experiment](" << rel << ")\n";
  }
#endif
  write(o, section, heading, s.str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "slosh validation studies: coupled runs of the scene files, tables into VALIDATION.md"};
  Options o;
  std::string study = "all";
  int threads = 0;
  std::vector<std::string> dts;
  app.add_option(
         "--study", study,
         "baffle | les | ppe | convergence | image | causes | load | damage | dambreak | all")
      ->capture_default_str()
      ->check(CLI::IsMember({"baffle", "les", "ppe", "convergence", "image", "causes", "load",
                             "damage", "dambreak", "all"}));
  app.add_option("--end", o.end, "simulated seconds per run (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--start", o.start, "measure from this time on (s; start-up cycles excluded)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ppe-dt", o.ppe_dt, "ppe: the fixed step of the Eq. 8 / Eq. 34 pair (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--ppe-end", o.ppe_end, "ppe: simulated seconds of the fixed-step pair (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--dt", dts,
                 "convergence: time steps, 'adaptive' or seconds [adaptive 5e-4 2.5e-4]");
  app.add_option(
         "--l0", o.l0s,
         "convergence, load: spacings (m); a single one: no spacing rows; dambreak: spacings, "
         "the two finest also in the plot [0.0073 0.00365 0.002: L/20, L/40, L/73]")
      ->capture_default_str();
  app.add_option("--threads,-j", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  app.add_option("--jobs", o.jobs,
                 "convergence: runs at a time, one OpenMP thread each when more than one")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--section", o.section,
                 "convergence: write a table of its own (study-convergence-SECTION) beside the "
                 "default one");
  app.add_option("--set", o.sets,
                 "KEY=VALUE scene overrides for every run, e.g. time.dt_max=2.5e-4");
  app.add_option(
      "--series", o.series,
      "write each run's per-step tip_dx, wave_right, p_right to DIR/RUN.csv (also at each "
      "progress line, so a stopped run keeps its samples)");
  app.add_flag("--reuse-series", o.reuse_series,
               "read a run back from its --series file when that run finished (its '# done' "
               "line) instead of running it again");
  app.add_option("--convergence-plot", o.convergence_plot,
                 "convergence: the spacing plot (PNG; linked from the section; empty: none)")
      ->capture_default_str();
  app.add_option("--checkpoint", o.checkpoints,
                 "save each run's state to DIR/RUN.ckpt at every progress line (5 min); a run "
                 "that finds its file resumes from it (bitwise; wall times then add both parts), "
                 "a run that ends removes it");
  app.add_option("--out", o.out, "the Markdown file that receives the tables")
      ->capture_default_str();
  app.add_option("--option-l0", o.option_l0, "dambreak: the spacing of the model-option rows (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--plot", o.plot,
                 "dambreak: the front plot (PNG; linked from the section; empty: none)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (!dts.empty()) o.dts = dts;
  if (threads > 0) omp_set_num_threads(threads);
  o.command = "build/bench/slosh_validation_table";
  for (int a = 1; a < argc; ++a) o.command += std::string(" ") + argv[a];
  try {
    if (study == "baffle" || study == "all") baffle_study(o);
    if (study == "les" || study == "all") les_study(o);
    if (study == "ppe" || study == "all") ppe_study(o);
    if (study == "damage" || study == "all") damage_study(o);
    if (study == "convergence" || study == "all") convergence_study(o);
    if (study == "image" || study == "all") image_study(o);
    if (study == "causes" || study == "all") causes_study(o);
    if (study == "load" || study == "all") load_study(o);
    if (study == "dambreak" || study == "all")
      dambreak_study(o, app.count("--l0") ? o.l0s : std::vector<double>{0.0073, 0.00365, 0.002});
  } catch (const std::exception& e) {
    std::cerr << "slosh_validation_table: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
