// Implicit pressure Poisson equation (Yang et al. 2018, Eq. 8 and the improved Eq. 34) with the
// free-surface condition of Eq. 11. Every particle but the dummies is treated as fluid (the
// paper's FSI step 1). With surface pressures eliminated (p = 0) the Laplacian of Eq. 6 gives
//   sum_j w_ij (p_i - p_j) = -(lambda n0 / 2d) * rhs_i   (Laplacian radius for w, n0, lambda),
// a symmetric, diagonally dominant M-matrix: SPD, so Cholesky or CG apply.
//   Eq. 8:  rhs_i = -alpha rho/dt^2 (n*_i - n0)/n0, alpha the relaxation of Koshizuka's sample
//           code (without it the density error of each step returns as velocity noise ~ l0/dt)
//   Eq. 34: rhs_i =  a rho/dt div(v*)_i - gamma rho/dt^2 (n*_i - n0)/n0, a = 1 as printed
//           (a < 1, the divergence weight: each step removes only a share a of the divergence)
//           each step removes a fraction gamma of the compression, a rate gamma/dt per second;
//           with a relaxation time tau (scene) gamma = min(1, dt/tau) holds that rate at 1/tau
// Negative pressures are clipped to zero after the solve (no tension in the particle fluid).
// Surface value: a surface particle's centre lies l0/2 inside the fluid's edge, so p = 0 imposed
// on it puts the free surface l0/2 too low (a still tank then reads rho g l0/2 short everywhere,
// -6.6 % at l0 = 4 mm with the corrected gradient). With surface_offset the Dirichlet value is the
// pressure extrapolated inwards from p = 0 on the true surface with the hydrostatic gradient of
// the body force f (gravity and the tank frame's inertial terms): p_s = rho offset max(0, f.m),
// m the inward unit normal sum_j w_ij r_ij/|r_ij| (normalised). The fluid's own acceleration is
// left out (it is not known before the solve); f.m <= 0 (surfaces facing down, walls) gives 0.
// Only fluid and solid-marker particles take it; wall particles keep p = 0.
#pragma once

#include <Eigen/Sparse>
#include <cstdint>
#include <vector>

#include "sim/core/kernel.h"
#include "sim/core/neighbour_grid.h"
#include "sim/core/particles.h"
#include "sim/core/scene.h"
#include "sim/fluid/pressure_solver.h"

namespace slosh {

struct PpeSettings {
  double density = 1000;          // kg/m^3
  double dt = 1e-3;               // s
  double n0 = 1;                  // number density radius (source, surface)
  double n0_lap = 1, lambda = 1;  // Laplacian radius
  double beta = 0.97;
  PressureSource source = PressureSource::Density;
  double gamma = 0.01;
  double relaxation = 1.0;         // scales the Eq. 8 source
  double divergence_weight = 1.0;  // scales Eq. 34's divergence term
  // distance (m) from a surface particle's centre out to the free surface where p = 0; 0 puts
  // p = 0 on the surface particles themselves (Eq. 11 as printed)
  double surface_offset = 0;
  // side (m) of the cells that order the unknowns (column by column of cells, bottom to top in
  // each): the incomplete-Cholesky preconditioners lose most of their strength, and the solve its
  // memory locality, on the particles' own order once sloshing has mixed them. 0: particle order.
  double order_cell = 0;
  // Coupling radius (m) of the matrix (the Laplacian's re). With the cell order and at least
  // kSplitRows unknowns, the columns of cells split in two halves and the band between them
  // (coupling_radius wide), ordered last: no entry couples the halves, so an incomplete Cholesky
  // factor and its triangular solves run on both halves at once. 0: no split.
  double coupling_radius = 0;
};

// Systems below this many unknowns are not split (the two threads would not pay).
constexpr int kSplitRows = 2048;

// The settings a scene gives: k for number density and surface, k_lap for the Laplacian.
PpeSettings ppe_settings(const SceneDesc& sc, const KernelConstants& k,
                         const KernelConstants& k_lap, double dt);

struct PpeSystem {
  std::vector<int> unknown_of;            // particle -> row, -1 if Dirichlet or dummy
  std::vector<int> particle_of;           // row -> particle
  std::vector<std::uint64_t> order_keys;  // cell and particle of each row, sorted
  // rows [0, left_end) and [left_end, right_end) share no entry; [right_end, rows) is the band
  // between them (without a split both are the row count)
  int left_end = 0, right_end = 0;
  std::vector<char> surface;   // particle is on the free surface (Eq. 11)
  Eigen::VectorXd p_surface;   // Dirichlet value of each surface particle (0 elsewhere)
  std::vector<int> row_start;  // offsets of A's rows (= its columns: A is symmetric)
  // assembly's scratch: the rows unsorted, the next free entry of each row
  std::vector<int> scratch_col, row_next;
  std::vector<double> scratch_value;
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b, x;
};

// Eq. 11: n*_i < beta n0 marks a surface particle (dummies never take part).
void detect_free_surface(const Eigen::VectorXd& n, const std::vector<Kind>& kind, double threshold,
                         std::vector<char>& surface);

// Builds A and b at the predicted positions; v_star is used by the mixed source only. body: the
// body acceleration (gravity and the tank frame's inertial terms) at each particle, used for the
// surface values when set.surface_offset > 0 (may be null otherwise).
void assemble_ppe(const NeighbourList& nl, const ParticleState& s, const Eigen::Matrix2Xd& v_star,
                  const PpeSettings& set, PpeSystem& sys, const Eigen::Matrix2Xd* body = nullptr);

// Solves and scatters into p (0 on the surface and for dummies, negatives clipped).
void solve_ppe(PpeSystem& sys, PressureSolver& solver, Eigen::VectorXd& p);

}  // namespace slosh
