// Pressure-solve benchmark: the PPE of the still oil tank (0.609 x 0.115 m of oil) at two
// spacings, solved by CHOLMOD and by ICCG (incomplete Cholesky in the particles' natural order, as
// runs use it, and in Eigen's minimum-degree order) in the same run, with the particles in their
// lattice order and shuffled (the worst case for the natural order); writes its table into
// BENCHMARKS.md between the ppe-bench markers. Options: slosh_ppe_bench --help.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

#include "bench/machine_info.h"
#include "bench/markdown_section.h"
#include "bench/repeat_options.h"
#include "sim/core/kernel.h"
#include "sim/core/neighbour_grid.h"
#include "sim/core/particle_setup.h"
#include "sim/fluid/mps_operators.h"
#include "sim/fluid/pressure_poisson.h"
#include "sim/fluid/pressure_solver.h"

namespace {

using namespace slosh;

struct Row {
  double l0;
  bool shuffled;
  long unknowns, nonzeros;
  double cholmod_ms, cg_ms, amd_ms, amg_ms;
  int cg_iterations, amd_iterations, amg_iterations, amg_levels;
  double rel_diff;
};

Row measure(double l0, bool shuffled, int repeat) {
  SceneDesc sc;
  sc.l0 = l0;
  sc.fluid_blocks.push_back({{0, 0}, {0.609, 0.115}});
  TankLayout layout;
  ParticleState s = build_particles(sc, layout);
  for (Eigen::Index i = 0; i < s.size(); ++i)  // a small compression, as after a gravity step
    if (s.kind[i] == Kind::Fluid) s.x(1, i) *= 0.999;
  if (shuffled) s = shuffled_particles(s, 12345);
  const KernelConstants k = reference_constants(l0, 2.1 * l0),
                        kl = reference_constants(l0, 3.1 * l0);
  NeighbourList nl;
  nl.set_box(Eigen::Vector2d(-0.02, -0.02), Eigen::Vector2d(0.63, 0.37), k.re, kl.re);
  nl.build(s.x);
  number_density(nl, s.n);
  const PpeSettings set = ppe_settings(sc, k, kl, 1e-3);
  PpeSystem sys;
  assemble_ppe(nl, s, s.v, set, sys);
  auto chol = make_pressure_solver(PressureSolverKind::Cholmod, sc.cg_tolerance);
  auto cg = make_pressure_solver(PressureSolverKind::Cg, sc.cg_tolerance, IcOrdering::Natural);
  auto amd = make_pressure_solver(PressureSolverKind::Cg, sc.cg_tolerance, IcOrdering::Amd);
  // rebuilt for each solve: a cold solve includes the hierarchy's setup
  auto amg = make_pressure_solver(PressureSolverKind::Amg, sc.cg_tolerance, IcOrdering::Natural, 1);
  Eigen::VectorXd p_chol = Eigen::VectorXd::Zero(s.size()), p_cg = p_chol, p_amd = p_chol,
                  p_amg = p_chol;
  // the fastest of the repeats: on a shared machine the others measure the neighbours too
  auto time_ms = [&](PressureSolver& solver, Eigen::VectorXd& p) {
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
      p.setZero();  // cold start: the warm start of a run only helps CG
      const auto t0 = std::chrono::steady_clock::now();
      solve_ppe(sys, solver, p);
      best = std::min(
          best,
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
  };
  Row row{l0, shuffled, sys.A.rows(), sys.A.nonZeros(), 0, 0, 0, 0, 0, 0, 0, 0, 0};
  row.cholmod_ms = time_ms(*chol, p_chol);
  row.cg_ms = time_ms(*cg, p_cg);
  row.cg_iterations = cg->last_iterations();
  row.amd_ms = time_ms(*amd, p_amd);
  row.amd_iterations = amd->last_iterations();
  row.amg_ms = time_ms(*amg, p_amg);
  row.amg_iterations = amg->last_iterations();
  row.amg_levels = amg->levels();
  row.rel_diff =
      std::max({(p_chol - p_cg).norm(), (p_chol - p_amd).norm(), (p_chol - p_amg).norm()}) /
      p_chol.norm();
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  slosh::bench::RepeatOptions options{"slosh_ppe_bench", "solves", "ppe-bench", 5};
  if (const auto status = slosh::bench::parse_repeat_options(argc, argv, options)) return *status;
  const int repeat = options.repeat;
  std::ostringstream table;
  table << "Rows written by bench/ppe_bench.cpp (`build/bench/slosh_ppe_bench --repeat " << repeat
        << "`): one cold solve of the still oil tank's PPE (0.1 % compression), fastest of the "
           "repeats,\n"
        << "assembly excluded; ICCG to a relative residual of " << SceneDesc{}.cg_tolerance
        << " (the scenes' default), its incomplete Cholesky factor in\n"
        << "the particles' own order (natural, what runs use) and in Eigen's minimum-degree order "
           "(AMD,\n"
        << "recomputed with each factorisation). Particles in the tank's lattice order, and "
           "shuffled.\n"
        << "All solvers in one run, on " << slosh::bench::cpu_model() << " (1-min load "
        << slosh::bench::load_average() << " at the start).\n\n"
        << "| l0 (mm) | particle order | unknowns | nonzeros | CHOLMOD ms | ICCG natural ms | "
           "iterations | ICCG AMD ms | iterations | AMG-CG ms | iterations | levels | ICCG natural "
           "us/unknown | AMG-CG us/unknown | max |p - p_chol| / |p_chol| |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (double l0 : {0.004, 0.002, 0.001})
    for (bool shuffled : {false, true}) {
      const Row r = measure(l0, shuffled, repeat);
      char line[400];
      std::snprintf(line, sizeof line,
                    "| %.0f | %s | %ld | %ld | %.1f | %.1f | %d | %.1f | %d | %.1f | %d | %d | "
                    "%.2f | %.2f | %.1e |\n",
                    1e3 * r.l0, r.shuffled ? "shuffled" : "lattice", r.unknowns, r.nonzeros,
                    r.cholmod_ms, r.cg_ms, r.cg_iterations, r.amd_ms, r.amd_iterations, r.amg_ms,
                    r.amg_iterations, r.amg_levels, 1e3 * r.cg_ms / r.unknowns,
                    1e3 * r.amg_ms / r.unknowns, r.rel_diff);
      std::fputs(line, stdout);
      table << line;
    }
  if (!options.write) return 0;
  slosh::bench::write_marked_section(std::string(SLOSH_SOURCE_DIR) + "/BENCHMARKS.md",
                                     options.section, "## Pressure solve (sim/pressure_solver.*)",
                                     table.str());
  return 0;
}
