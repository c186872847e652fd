#include "sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <string>

#include "sim/core/kernel.h"
#include "sim/core/neighbour_grid.h"
#include "sim/core/particle_setup.h"
#include "sim/core/tank_motion.h"
#include "sim/coupling/fsi_coupling.h"
#include "sim/fluid/collision.h"
#include "sim/fluid/mps_operators.h"
#include "sim/fluid/pressure_poisson.h"
#include "sim/fluid/pressure_solver.h"
#include "sim/fluid/smagorinsky.h"
#include "sim/io/state_io.h"

namespace slosh {
namespace {

class StageClock {
 public:
  explicit StageClock(double& into) : into_(into), start_(std::chrono::steady_clock::now()) {}
  ~StageClock() {
    into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double& into_;
  std::chrono::steady_clock::time_point start_;
};

// What the scene fixes, built once and only read by the stages.
struct Model {
  SceneDesc sc;
  KernelConstants kc;      // number density and gradient radius
  KernelConstants kc_lap;  // Laplacian radius
  TankMotion motion;
  TankLayout layout;
  std::vector<char> movable;  // fluid particles: moved by the fluid equations
  Eigen::VectorXd mass;

  // lays out the particles into `particles` (the initial state)
  Model(const SceneDesc& scene, ParticleState& particles) : sc(scene) {
    particles = build_particles(sc, layout);
    kc = reference_constants(sc.l0, sc.re_factor * sc.l0);
    kc_lap = reference_constants(sc.l0, sc.re_laplacian_factor * sc.l0);
    motion = TankMotion(sc.tank_moving, sc.roll_amplitude_deg, sc.roll_period, sc.gravity,
                        Eigen::Vector2d(layout.width / 2, 0));
    const auto count = particles.size();
    movable.assign(static_cast<std::size_t>(count), 0);
    mass.setConstant(count, sc.density * sc.l0 * sc.l0);
    for (Eigen::Index i = 0; i < count; ++i) movable[i] = particles.kind[i] == Kind::Fluid;
  }
};

// What carries from one step to the next: with the solids' and the pressure solver's own state,
// exactly what a checkpoint saves (state_fields below).
struct State {
  ParticleState particles;
  double t = 0, dt = 0;
  long steps = 0;
  long crossings = 0;
  StageTimings timings;
};

// Scratch the stages rebuild every step.
struct Workspace {
  NeighbourList nl;
  PpeSystem ppe;
  SpsField sps;
  Eigen::Matrix2Xd v_star;
  Eigen::Matrix2Xd x_old;        // r^n, consistent with the collision-corrected r* and v*
  Eigen::Matrix2Xd body_accel;   // the body acceleration at r*, for the PPE's surface values
  Eigen::Matrix2Xd marker_grad;  // grad p at one solid's markers
  Eigen::Matrix2Xd collision_scratch;
  std::vector<std::uint64_t> renumber_keys;  // cell and index of each fluid particle
  std::vector<int> fluid_slots, new_of_old;
  ParticleState renumber_scratch;
};

// --- the stages of a step (docs/DESIGN.md section 2); each takes what it reads and writes

[[noreturn]] void fail(const State& st, const std::string& why) {
  throw SimulationError("step " + std::to_string(st.steps) + ", t = " + std::to_string(st.t) +
                        " s: " + why);
}

double choose_dt(const Model& m, const State& st) {
  if (m.sc.fixed_dt) return *m.sc.fixed_dt;
  double vmax = 0;
  for (Eigen::Index i = 0; i < st.particles.size(); ++i)
    if (m.movable[i]) vmax = std::max(vmax, st.particles.v.col(i).norm());
  double step = m.sc.dt_max;
  if (vmax > 0) step = std::min(step, m.sc.courant * m.sc.l0 / vmax);
  if (m.sc.viscosity > 0) step = std::min(step, 0.2 * m.sc.l0 * m.sc.l0 / m.sc.viscosity);
  return step;
}

// The fluid particles renumbered by neighbour cell, row by row (resolution.renumber_interval), so
// that a particle's neighbours keep nearby indices once sloshing has mixed the lattice: the lists'
// sort by j and the stages' reads stay cheap. Fluid particles only trade their slots among
// themselves, so the model's per-particle constants hold; the lists are built anew.
void renumber_fluid(State& st, Workspace& ws, PressureSolver& solver) {
  StageClock clock(st.timings.neighbours);
  ParticleState& ps = st.particles;
  const int count = static_cast<int>(ps.size());
  if (count > 0xffffff) return;  // the key's 24 bits of index
  ws.renumber_keys.clear();
  ws.fluid_slots.clear();
  for (int i = 0; i < count; ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    ws.fluid_slots.push_back(i);
    ws.renumber_keys.push_back((ws.nl.cell_of(ps.x(0, i), ps.x(1, i)) << 24) |
                               static_cast<std::uint64_t>(i));
  }
  std::sort(ws.renumber_keys.begin(), ws.renumber_keys.end());
  ws.new_of_old.resize(static_cast<std::size_t>(count));
  std::iota(ws.new_of_old.begin(), ws.new_of_old.end(), 0);
  for (std::size_t k = 0; k < ws.fluid_slots.size(); ++k)
    ws.new_of_old[ws.renumber_keys[k] & 0xffffff] = ws.fluid_slots[k];
  ws.renumber_scratch = ps;
  permute_particles(ws.renumber_scratch, ws.new_of_old, ps);
  solver.renumber(ws.new_of_old);
  ws.nl.build(ps.x);
}

// lists (or with candidates_only, the candidates alone) exact at the particles' positions
void update_neighbours(State& st, Workspace& ws, bool candidates_only = false) {
  StageClock clock(st.timings.neighbours);
  try {
    if (candidates_only)
      ws.nl.update_candidates(st.particles.x);
    else
      ws.nl.update(st.particles.x);
  } catch (const std::runtime_error& e) {
    fail(st, e.what());
  }
}

// explicit stage (Eq. 27): viscosity, SPS stress (LES) and body forces in the tank frame -> v*
void explicit_forces(const Model& m, State& st, Workspace& ws) {
  StageClock clock(st.timings.explicit_forces);
  const ParticleState& ps = st.particles;
  const int count = static_cast<int>(ps.size());
  ws.v_star = ps.v;
  const bool les = m.sc.turbulence == TurbulenceModel::Smagorinsky;
  if (les)
    smagorinsky_stress(ws.nl, ps.kind, ps.v, m.kc.n0, m.sc.smagorinsky_cs,
                       m.sc.filter_width_factor * m.sc.l0, ws.sps);
  const double dt = st.dt;
  const BodyFrame body = m.motion.frame(st.t);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    if (!m.movable[i]) continue;
    Eigen::Vector2d a = m.sc.viscosity * laplacian(ws.nl, ps.kind, ps.v, i, m.kc_lap.lambda,
                                                   m.kc_lap.n0, m.sc.wall_slip) +
                        body.acceleration(ps.x.col(i), ps.v.col(i));
    if (les) a += sps_force(ws.nl, ps.kind, ws.sps, i, m.kc.n0);  // Eq. 27's F_sps
    ws.v_star.col(i) = ps.v.col(i) + dt * a;
  }
}

// predicted positions r* = r^n + dt v* of the fluid (the markers': from the solids' predictor)
void predict_positions(const Model& m, State& st, const Workspace& ws) {
  for (Eigen::Index i = 0; i < st.particles.size(); ++i)
    if (m.movable[i]) st.particles.x.col(i) += st.dt * ws.v_star.col(i);
}

// FSI step 1 (with the explicit stage): each solid advances under its elastic and body forces;
// its markers take the predicted positions and v* = their displacement rate (fsi_coupling.h)
void solid_predict(const Model& m, State& st, Workspace& ws, std::vector<SolidCoupling>& solids) {
  StageClock clock(st.timings.solid);
  for (auto& c : solids) c.predict(st.t, st.dt, m.motion, st.particles, ws.v_star);
}

// last line of defence behind walls and collisions: reflect off the tank's inner faces
void keep_inside(const Model& m, Eigen::Matrix2Xd& x, Eigen::Matrix2Xd& v, long& crossings) {
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    if (!m.movable[i]) continue;
    for (int d = 0; d < 2; ++d) {
      const double hi = d == 0 ? m.layout.width : m.layout.height;
      if (x(d, i) < 0) {
        ++crossings;
        x(d, i) = 0.05 * m.sc.l0;
        v(d, i) = std::abs(v(d, i)) * m.sc.collision_restitution;
      } else if (x(d, i) > hi) {
        ++crossings;
        x(d, i) = hi - 0.05 * m.sc.l0;
        v(d, i) = -std::abs(v(d, i)) * m.sc.collision_restitution;
      }
    }
  }
}

// collision correction (Eqs. 28-31) on the predicted state r*, v*, before the pressure sees it
void collisions(const Model& m, State& st, Workspace& ws) {
  StageClock clock(st.timings.correction);
  CollisionSettings cs{m.sc.collision_distance * m.sc.l0,
                       m.sc.collision_wall_distance.value_or(m.sc.collision_distance) * m.sc.l0,
                       m.sc.collision_restitution, st.dt};
  collision_correction(ws.nl, st.particles.kind, m.movable, m.mass, cs, st.particles.x, ws.v_star,
                       ws.collision_scratch);
  keep_inside(m, st.particles.x, ws.v_star, st.crossings);
}

// number density, the PPE (Eq. 8 or Eq. 34) at r* and its solve -> p
void pressure_stage(const Model& m, State& st, Workspace& ws, PressureSolver& solver) {
  StageClock clock(st.timings.pressure);
  ParticleState& ps = st.particles;
  number_density(ws.nl, ps.n);
  const PpeSettings set = ppe_settings(m.sc, m.kc, m.kc_lap, st.dt);
  ws.body_accel.resize(2, ps.size());
  const BodyFrame body = m.motion.frame(st.t);
  for (Eigen::Index i = 0; i < ps.size(); ++i)
    ws.body_accel.col(i) = body.acceleration(ps.x.col(i), ws.v_star.col(i));
  assemble_ppe(ws.nl, ps, ws.v_star, set, ws.ppe, &ws.body_accel);
  try {
    solve_ppe(ws.ppe, solver, ps.p);
    st.timings.pressure_iterations += solver.last_iterations();
  } catch (const std::runtime_error& e) {
    fail(st, std::string("pressure solve: ") + e.what());
  }
}

// Eq. 9 and Eq. 10: v = v* - dt/rho grad p, r = r^n + dt v
void correct_velocities(const Model& m, State& st, const Workspace& ws) {
  StageClock clock(st.timings.pressure);
  ParticleState& ps = st.particles;
  const int count = static_cast<int>(ps.size());
  const double dt = st.dt;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    if (!m.movable[i]) continue;
    ps.v.col(i) = ws.v_star.col(i) -
                  dt / m.sc.density *
                      pressure_gradient(ws.nl, ps.kind, ps.p, i, m.kc.n0, m.sc.gradient_correction);
    ps.x.col(i) = ws.x_old.col(i) + dt * ps.v.col(i);
  }
}

// FSI step 2: each solid redoes its step from r^n with the pressure force of its markers added
// (held over the step); the markers move with it
void solid_correct(const Model& m, State& st, Workspace& ws, std::vector<SolidCoupling>& solids) {
  StageClock clock(st.timings.solid);
  for (auto& c : solids) {
    const auto& markers = c.markers();
    ws.marker_grad.resize(2, static_cast<Eigen::Index>(markers.size()));
    for (std::size_t k = 0; k < markers.size(); ++k)
      ws.marker_grad.col(static_cast<Eigen::Index>(k)) = pressure_gradient(
          ws.nl, st.particles.kind, st.particles.p, markers[k], m.kc.n0, m.sc.gradient_correction);
    c.correct(st.dt, ws.marker_grad, st.particles);
  }
}

// where a blow-up happened is the first thing a diagnosis needs
std::string describe(const Model& m, const ParticleState& ps, Eigen::Index i) {
  static const char* const names[] = {"fluid", "wall", "dummy", "solid"};
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s particle %ld at (%.4f, %.4f) m, p = %.4g Pa, n/n0 = %.3f",
                names[static_cast<int>(ps.kind[i])], static_cast<long>(i), ps.x(0, i), ps.x(1, i),
                ps.p[i], ps.n[i] / m.kc.n0);
  return buf;
}

// a sane bound for any particle: 50 x the speed of a wave as deep as the tank
double speed_limit(const Model& m) {
  return 50.0 * std::sqrt(m.sc.gravity * m.layout.height);
}

// finite values, the speed bound; the solids are advanced apart from the fluid state (fine
// particles, sub-stepped): the same checks on their own particles, and that none got past a tank
// wall (the wall contact should make that impossible; a slip would otherwise go unnoticed)
void check_state(const Model& m, const State& st, const std::vector<SolidCoupling>& solids) {
  const ParticleState& ps = st.particles;
  double vmax = 0;
  Eigen::Index fastest = 0;
  for (Eigen::Index i = 0; i < ps.size(); ++i) {
    if (!std::isfinite(ps.x(0, i) + ps.x(1, i) + ps.v(0, i) + ps.v(1, i) + ps.p[i]))
      fail(st, "non-finite value at particle " + std::to_string(i));
    const double speed = ps.v.col(i).norm();
    if (speed > vmax) {
      vmax = speed;
      fastest = i;
    }
  }
  const double limit = speed_limit(m);
  if (vmax > limit)
    fail(st, "blow-up: speed " + std::to_string(vmax) + " m/s exceeds " + std::to_string(limit) +
                 " m/s, " + describe(m, ps, fastest) +
                 " (try a smaller time.fixed_dt, time.dt_max or time.courant)");
  for (std::size_t k = 0; k < solids.size(); ++k) {
    const std::string why = solid_state_problem(solids[k].solid(), limit);
    if (!why.empty())
      fail(st, "solid " + std::to_string(k) + ": " + why + " (try a smaller time.fixed_dt)");
  }
}

}  // namespace

struct Simulation::Impl {
  State st;  // first: the model's constructor lays out its particles
  const Model m;
  Workspace ws;
  std::vector<SolidCoupling> solids;       // each solid's model, state and scratch
  std::unique_ptr<PressureSolver> solver;  // and its reused preconditioner (checkpointed)
  PressureSolverKind solver_kind = PressureSolverKind::Auto;

  explicit Impl(const SceneDesc& scene) : m(scene, st.particles) {
    const double margin = 4 * m.sc.l0;
    ws.nl.set_box(Eigen::Vector2d(-margin, -margin),
                  Eigen::Vector2d(m.layout.width + margin, m.layout.height + margin), m.kc.re,
                  m.kc_lap.re, m.sc.neighbour_skin * m.sc.l0);
    const auto& kind = st.particles.kind;
    const auto ppe_particles = static_cast<std::size_t>(
        std::count_if(kind.begin(), kind.end(), [](Kind k) { return k != Kind::Solid; }));
    solver_kind = resolve_pressure_solver(m.sc.pressure_solver, ppe_particles);
    solver = make_pressure_solver(solver_kind, m.sc.cg_tolerance, IcOrdering::Natural,
                                  m.sc.preconditioner_interval);
    // the solids' own contact with the tank's inner faces (loose pieces; solid_wall_contact.h)
    SolidWallContact walls;
    walls.enabled = true;
    walls.hi = Eigen::Vector2d(m.layout.width, m.layout.height);
    walls.restitution = m.sc.collision_restitution;
    for (std::size_t k = 0; k < m.sc.solids.size(); ++k) {
      try {
        solids.emplace_back(m.sc.solids[k], m.sc.l0, m.layout.solid_markers[k], st.particles,
                            walls);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("key \"solids." + std::to_string(k) + "\": " + e.what());
      }
      solids.back().place_markers(st.particles);
    }
    ws.nl.build(st.particles.x);
    number_density(ws.nl, st.particles.n);
    st.dt = choose_dt(m, st);
  }

  // the paper's Fig. 1
  void step() {
    if (m.sc.renumber_interval > 0 && st.steps % m.sc.renumber_interval == 0)
      renumber_fluid(st, ws, *solver);
    update_neighbours(st, ws);
    explicit_forces(m, st, ws);
    predict_positions(m, st, ws);
    solid_predict(m, st, ws, solids);
    update_neighbours(st, ws, true);  // the collisions compute their distances from r*
    collisions(m, st, ws);
    update_neighbours(st, ws);
    ws.x_old = st.particles.x - st.dt * ws.v_star;
    pressure_stage(m, st, ws, *solver);
    correct_velocities(m, st, ws);
    solid_correct(m, st, ws, solids);
    keep_inside(m, st.particles.x, st.particles.v, st.crossings);
    st.t += st.dt;
    ++st.steps;
    check_state(m, st, solids);
    st.dt = choose_dt(m, st);
  }

  // the State's fields, in checkpoint order (St: State or const State); the model is rebuilt
  // from the scene
  template <class St, class Archive>
  static void state_fields(St& st, Archive& a) {
    auto& p = st.particles;
    a(p.x, p.v, p.p, p.n, p.kind, p.spacing, p.stress, p.broken);
    a(st.t, st.dt, st.steps, st.crossings, st.timings);
  }
};

namespace {
constexpr char kStateMagic[] = "slosh-state-3";
}

void Simulation::save_state(std::ostream& out) const {
  StateWriter w(out);
  w(std::string(kStateMagic), static_cast<long>(impl_->solids.size()));
  Impl::state_fields(impl_->st, w);
  for (const auto& c : impl_->solids) c.save_state(w);
  impl_->solver->save_state(w);
}

void Simulation::load_state(std::istream& in, const std::string& what) {
  StateReader r(in, what);
  std::string magic;
  long solids = 0;
  r(magic, solids);
  if (magic != kStateMagic) r.fail("not a slosh checkpoint (or of another version)");
  if (solids != static_cast<long>(impl_->solids.size()))
    r.fail(std::to_string(solids) + " solids where the scene has " +
           std::to_string(impl_->solids.size()) + " (another scene?)");
  Impl::state_fields(impl_->st, r);
  const auto& kind = impl_->st.particles.kind;
  const auto& movable = impl_->m.movable;
  if (kind.size() != movable.size()) r.fail("particle kinds do not fit the scene (another scene?)");
  for (std::size_t i = 0; i < kind.size(); ++i)
    if (static_cast<int>(kind[i]) > static_cast<int>(Kind::Solid) ||
        (kind[i] == Kind::Fluid) != (movable[i] != 0))
      r.fail("particle " + std::to_string(i) + " has another kind than in the scene");
  for (auto& c : impl_->solids) c.load_state(r);
  impl_->solver->load_state(r, static_cast<int>(impl_->st.particles.size()));
}

Simulation::Simulation(const SceneDesc& scene) : impl_(std::make_unique<Impl>(scene)) {}
Simulation::~Simulation() = default;
void Simulation::step() {
  impl_->step();
}
double Simulation::time() const {
  return impl_->st.t;
}
double Simulation::dt() const {
  return impl_->st.dt;
}
long Simulation::steps() const {
  return impl_->st.steps;
}
long Simulation::neighbour_builds() const {
  return impl_->ws.nl.builds();
}
PressureSolverKind Simulation::pressure_solver() const {
  return impl_->solver_kind;
}
double Simulation::roll_deg() const {
  return impl_->m.motion.theta(impl_->st.t) * 180.0 / M_PI;
}
const ParticleState& Simulation::state() const {
  return impl_->st.particles;
}
const SceneDesc& Simulation::scene() const {
  return impl_->m.sc;
}
const StageTimings& Simulation::timings() const {
  return impl_->st.timings;
}
double Simulation::n0() const {
  return impl_->m.kc.n0;
}
long Simulation::wall_crossings() const {
  return impl_->st.crossings;
}
const std::vector<std::string>& Simulation::warnings() const {
  return impl_->m.layout.warnings;
}
double Simulation::lambda() const {
  return impl_->m.kc.lambda;
}
int Simulation::solid_count() const {
  return static_cast<int>(impl_->solids.size());
}
const ElasticSolid& Simulation::solid(int k) const {
  return impl_->solids.at(static_cast<std::size_t>(k)).solid();
}
SolidStepCounts Simulation::solid_step_counts(int k) const {
  return impl_->solids.at(static_cast<std::size_t>(k)).step_counts();
}

ParticleCounts Simulation::counts() const {
  ParticleCounts c;
  for (auto k : impl_->st.particles.kind) {
    if (k == Kind::Fluid) ++c.fluid;
    if (k == Kind::Wall) ++c.wall;
    if (k == Kind::Dummy) ++c.dummy;
  }
  for (const auto& s : impl_->solids) c.solid += s.solid().size();
  return c;
}

Probes Simulation::probes() const {
  const auto& im = *impl_;
  ProbeSettings ps{im.m.sc.l0,
                   im.m.sc.density,
                   im.m.kc.n0,
                   im.m.sc.pressure_sensor_y,
                   im.m.sc.pressure_sensor_size,
                   im.m.sc.dam_break_front};
  Probes p = measure_fluid_probes(im.st.particles, im.m.layout, ps);
  p.t = im.st.t;
  if (!im.solids.empty()) {
    const ElasticSolid& first = im.solids.front().solid();
    const Eigen::Vector2d d = first.tip_position() - first.tip_rest_position();
    p.tip_dx = d.x();
    p.tip_dy = d.y();
  }
  for (const auto& c : im.solids) p.broken_bonds += c.solid().broken_bonds();
  p.roll_deg = roll_deg();
  if (im.st.steps == 0) {
    // before the first pressure solve the particles carry no pressure: the sensor reads the
    // still fluid's hydrostatic rho g (h - y), h the top of the fluid at the right wall
    const double surface = p.wave_right + im.m.layout.still_level;
    p.p_right =
        im.m.sc.density * im.m.sc.gravity * std::max(0.0, surface - im.m.sc.pressure_sensor_y);
  }
  return p;
}

Snapshot Simulation::snapshot() const {
  const auto& im = *impl_;
  Snapshot snap{im.st.t, roll_deg(), im.m.motion.pivot(), {}, {}, {}};
  Eigen::Index count = 0;
  for (auto k : im.st.particles.kind) count += k != Kind::Solid;
  for (const auto& c : im.solids) count += c.solid().size();
  ParticleState& out = snap.state;
  out.resize(count);
  snap.displacement.setZero(2, count);
  snap.fluid_load.setZero(2, count);
  Eigen::Index o = 0;
  for (Eigen::Index i = 0; i < im.st.particles.size(); ++i) {
    if (im.st.particles.kind[i] == Kind::Solid)
      continue;  // markers: the solids are drawn at their own size
    out.x.col(o) = im.st.particles.x.col(i);
    out.v.col(o) = im.st.particles.v.col(i);
    out.p[o] = im.st.particles.p[i];
    out.n[o] = im.st.particles.n[i];
    out.kind[o] = im.st.particles.kind[i];
    out.spacing[o] = im.st.particles.spacing[i];
    ++o;
  }
  for (const auto& c : im.solids) {
    const ElasticSolid& b = c.solid();
    const Eigen::VectorXd vm = b.von_mises();
    for (Eigen::Index k = 0; k < b.size(); ++k, ++o) {
      out.x.col(o) = b.x().col(k);
      out.v.col(o) = b.v().col(k);
      out.kind[o] = Kind::Solid;
      out.spacing[o] = b.spacing();
      out.stress[o] = vm[k];
      out.broken[o] = b.broken_per_particle()[k];
      snap.displacement.col(o) = b.x().col(k) - b.x0().col(k);
      snap.fluid_load.col(o) = b.particle_mass() * c.pressure_acceleration().col(k);
    }
  }
  return snap;
}

}  // namespace slosh
