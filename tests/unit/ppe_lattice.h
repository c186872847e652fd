// The MPS Laplacian of a square particle lattice, as the pressure Poisson equation builds it: the
// wide stencil (weights re/r - 1 out to re = 3.1 spacings) with p = 0 outside the square, as below
// a free surface; and the helpers the preconditioner tests share.
#pragma once

#include <Eigen/Sparse>
#include <cmath>
#include <random>
#include <vector>

#include "sim/fluid/pcg.h"

namespace slosh::testing {

inline Eigen::SparseMatrix<double> lattice_laplacian(int side) {
  const double re = 3.1;
  const int reach = 3;
  std::vector<Eigen::Triplet<double>> t;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int i = y * side + x;
      double diag = 0;
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const double r = std::hypot(dx, dy);
          if (r == 0 || r >= re) continue;
          const double w = re / r - 1;
          diag += w;
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && xx < side && yy >= 0 && yy < side) t.emplace_back(i, yy * side + xx, -w);
        }
      t.emplace_back(i, i, diag);
    }
  Eigen::SparseMatrix<double> A(side * side, side * side);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

inline CsrView view_of(const Eigen::SparseMatrix<double>& A) {
  return {static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr()};
}

inline Eigen::VectorXd random_vector(Eigen::Index n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = u(gen);
  return v;
}

}  // namespace slosh::testing
