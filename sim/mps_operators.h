// MPS particle interaction models (Yang et al. 2018, Eqs. 4-6; Koshizuka & Oka 1996).
// Dummy particles count only in the number density; the other operators skip them.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "neighbour_grid.h"
#include "particles.h"

namespace slosh {

constexpr int kDim = 2;

// Eq. 4: n_i = sum_j w_ij (dummy particles included).
void number_density(const NeighbourList& nl, Eigen::VectorXd& n);

// Eq. 6 applied to each velocity component: 2d/(lambda n0) sum_j (v_j - v_i) w_ij, with the
// Laplacian radius (Neighbour::w_lap); lambda and n0 belong to that radius.
Eigen::Vector2d laplacian(const NeighbourList& nl, const std::vector<Kind>& kind,
                          const Eigen::Matrix2Xd& v, int i, double lambda, double n0);

// d/n0 sum_j (v_j - v_i).r_ij / r_ij^2 w_ij.
double divergence(const NeighbourList& nl, const std::vector<Kind>& kind,
                  const Eigen::Matrix2Xd& v, int i, double n0);

// Pressure gradient, Eq. 5 in the form of Koshizuka & Oka (1996): sum_j (p_j - p_min,i) instead of
// (p_j + p_i). p_min is the lowest pressure among i and its neighbours; with it every pair repels,
// which keeps the particle distribution stable, and a uniform p gives no force.
Eigen::Vector2d pressure_gradient(const NeighbourList& nl, const std::vector<Kind>& kind,
                                  const Eigen::VectorXd& p, int i, double n0);

}  // namespace slosh
