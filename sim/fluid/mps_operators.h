// MPS particle interaction models (Yang et al. 2018, Eqs. 4-6; Koshizuka & Oka 1996).
// Dummy particles count only in the number density; the other operators skip them. The sums of
// w_ij run over the inner lists (NeighbourList::inner_begin: the terms with w_ij > 0).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/core/neighbour_grid.h"
#include "sim/core/particles.h"

namespace slosh {

constexpr int kDim = 2;

// Eq. 4: n_i = sum_j w_ij (dummy particles included).
void number_density(const NeighbourList& nl, Eigen::VectorXd& n);

// Eq. 6 applied to each velocity component: 2d/(lambda n0) sum_j (v_j - v_i) w_ij, with the
// Laplacian radius (Neighbour::w_lap); lambda and n0 belong to that radius. skip_walls leaves the
// wall particles out (each missing term counts as v_j = v_i: a zero normal gradient of v, the
// free-slip wall); otherwise they enter at rest (no-slip).
Eigen::Vector2d laplacian(const NeighbourList& nl, const std::vector<Kind>& kind,
                          const Eigen::Matrix2Xd& v, int i, double lambda, double n0,
                          bool skip_walls = false);

// d/n0 sum_j (v_j - v_i).r_ij / r_ij^2 w_ij.
double divergence(const NeighbourList& nl, const std::vector<Kind>& kind, const Eigen::Matrix2Xd& v,
                  int i, double n0);

// Pressure gradient, Eq. 5 in the form of Koshizuka & Oka (1996): sum_j (p_j - p_min,i) instead of
// (p_j + p_i). p_min is the lowest pressure among i and its neighbours; with it every pair repels,
// which keeps the particle distribution stable, and a uniform p gives no force.
// corrected: the normalisation d/n0 is replaced by the inverse of the corrective matrix
// C_i = sum_j w_ij r_ij r_ij^T / r_ij^2 (Khayyer & Gotoh 2011; Duan et al.), which equals
// (n0/d) I on a full lattice (so the two agree there) but keeps the gradient of a linear field
// exact on a truncated neighbourhood: at the free surface (one-sided, p = 0 particles) the standard
// form gives about half the gradient, and along a wall it couples the tangential slip of the fluid
// to the wall lattice. Falls back to d/n0 where det C < kCorrectionMinDet (n0/d)^2 (splashes).
constexpr double kCorrectionMinDet = 0.1;
Eigen::Vector2d pressure_gradient(const NeighbourList& nl, const std::vector<Kind>& kind,
                                  const Eigen::VectorXd& p, int i, double n0,
                                  bool corrected = false);

}  // namespace slosh
