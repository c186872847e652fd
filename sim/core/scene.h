// Scene description: everything a run needs, in SI units, tank frame (origin at the inner
// bottom-left corner, y up). Filled by the scene loader (app/), read-only for the solver.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace slosh {

struct Rect {
  Eigen::Vector2d min{0, 0}, max{0, 0};
};

enum class Side { Bottom, Top, Left, Right };

// Time integration of an elastic solid over one fluid step (elastic_solid.h): Implicit = one
// generalized-alpha step solved by Newton's method (solid_implicit.cpp); Explicit =
// symplectic-Euler sub-steps at the P-wave stability limit.
enum class SolidIntegrator { Implicit, Explicit };

struct SolidDesc {
  Rect rect;
  double density = 1100.0;        // kg/m^3
  double youngs_modulus = 4.0e6;  // Pa
  double poisson_ratio = 0.49;
  std::vector<Side> clamp;             // sides held fixed to the tank
  std::optional<double> break_strain;  // (l - l0)/l0 at which a bond breaks; none = unbreakable
  double spacing_ratio = 0.25;         // solid particle spacing / l0 (finer than the fluid's)
  double damping = 0.0;                // 1/s, mass-proportional velocity damping of the solid
  SolidIntegrator integrator = SolidIntegrator::Implicit;
};

enum class TurbulenceModel { Laminar, Smagorinsky };
enum class PressureSource { Density, Mixed };  // Eq. 8 | Eq. 34
enum class PressureSolverKind { Cholmod, Cg, Amg, Mic, Auto };
enum class SurfaceWaveStart { Shape, Velocity };

struct SceneDesc {
  std::string name = "scene";
  double gravity = 9.81;  // m/s^2

  // resolution
  double l0 = 0.004;                 // m, fluid particle spacing
  double re_factor = 2.1;            // re = re_factor * l0 (number density, gradient)
  double re_laplacian_factor = 3.1;  // Laplacian radius / l0 (Koshizuka's standard MPS)
  double neighbour_skin = 0.8;       // Verlet skin of the neighbour lists / l0 (speed only)
  int renumber_interval = 100;       // steps between renumberings of the fluid (0: never)
  double beta = 0.97;                // free-surface threshold on n*/n0

  // time
  double t_end = 1.0;              // s
  std::optional<double> fixed_dt;  // s; none = adaptive
  double courant = 0.2;            // adaptive: dt <= courant * l0 / |v|max
  double dt_max = 1.0e-3;          // s, adaptive upper bound

  // tank
  double tank_width = 0.609;   // m
  double tank_height = 0.345;  // m
  bool tank_moving = false;
  double roll_amplitude_deg = 4.0;  // Eq. 32 theta_max
  double roll_period = 1.4;         // s

  // fluid
  double density = 917.0;     // kg/m^3
  double viscosity = 5.0e-5;  // m^2/s, kinematic
  // the viscous term at the walls: false = no-slip (wall particles at rest in the Laplacian),
  // true = free slip (wall particles left out of it: no shear from the walls)
  bool wall_slip = false;
  std::vector<Rect> fluid_blocks;
  double surface_wave_amplitude = 0.0;  // m, initial free-surface a*cos(mode*pi*x/W)
  int surface_wave_mode = 1;
  // how the wave starts: Shape = the surface at its crest, at rest; Velocity = the surface flat,
  // moving with the mode's linear velocity field as it passes its mean level (particle_setup.h)
  SurfaceWaveStart surface_wave_start = SurfaceWaveStart::Shape;

  std::vector<Rect> walls;  // extra fixed wall rectangles
  std::vector<SolidDesc> solids;

  // models
  TurbulenceModel turbulence = TurbulenceModel::Laminar;
  double smagorinsky_cs = 0.12;
  double filter_width_factor = 1.0;  // Delta = factor * l0
  PressureSource pressure_source = PressureSource::Density;
  double pressure_gamma = 0.01;  // Eq. 34 relaxation
  // Eq. 34 with gamma = dt / tau in each step: the density term then relaxes the compression at a
  // rate 1/tau whatever the step (a fixed gamma relaxes it at gamma/dt per second); unset: gamma
  std::optional<double> pressure_relaxation_time;
  // Eq. 34's divergence term times this weight (1: as printed); below 1 the step removes only that
  // share of the predicted velocity's divergence, which damps a step-to-step (period 2 dt)
  // oscillation of the whole pressure field
  double pressure_divergence_weight = 1.0;
  double pressure_relaxation = 0.2;  // Eq. 8 source scale (Koshizuka's sample code uses 0.2)
  // pressure gradient with the corrective matrix (false: d/n0); with it the still tank stays flat
  // and the free-decay period matches linear theory (test_fluid_validation.cpp)
  bool gradient_correction = true;
  // in l0: p = 0 lies this far outside the surface particles' centres (0: on them, Eq. 11)
  double surface_offset = 0.5;
  // "auto": MIC(0)-CG below kAmgFromParticles PPE particles, AMG-CG from there
  // (resolve_pressure_solver, pressure_solver.h)
  PressureSolverKind pressure_solver = PressureSolverKind::Auto;
  // at 1e-8 the tip's range at a fixed 1e-4 s lay 7 % off 1e-9 and 1e-10; at the adaptive step
  // 1e-9 to 1e-11 and CHOLMOD agree within 3 % (VALIDATION.md 'cg-tolerance')
  double cg_tolerance = 1e-8;
  int preconditioner_interval = 10;               // matrices per MIC(0) factor / AMG hierarchy
  double collision_distance = 0.5;                // in units of l0 (Eqs. 28-31)
  std::optional<double> collision_wall_distance;  // in l0, against walls; unset: collision_distance
  double collision_restitution = 0.2;

  // output
  double probe_interval = 0.01;           // s
  double snapshot_interval = 1.0 / 30.0;  // s (one rendered frame each)
  double pressure_sensor_y = 0.015;       // m above the tank bottom, right wall
  double pressure_sensor_size = 0.006;    // m, the sensor face's extent along the wall
  bool dam_break_front = false;           // write front_x
};

}  // namespace slosh
