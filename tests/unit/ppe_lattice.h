// The MPS Laplacian of a square particle lattice, as the pressure Poisson equation builds it: the
// wide stencil (weights re/r - 1 out to re = 3.1 spacings) with p = 0 outside the square, as below
// a free surface; and the helpers the preconditioner tests share.
#pragma once

#include <gtest/gtest.h>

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

// M^-1 (apply(r, z): z = M^-1 r on n rows) symmetric to round-off and positive, on random pairs
template <class Apply>
void expect_symmetric_positive_definite(Apply apply, Eigen::Index n, unsigned seed) {
  for (unsigned k = 0; k < 3; ++k) {
    const Eigen::VectorXd u = random_vector(n, seed + k), v = random_vector(n, seed + 10 + k);
    Eigen::VectorXd Bu(n), Bv(n);
    apply(u.data(), Bu.data());
    apply(v.data(), Bv.data());
    const double a = v.dot(Bu), b = u.dot(Bv);
    EXPECT_NEAR(a, b, 1e-12 * (std::abs(a) + std::abs(b)));
    EXPECT_GT(u.dot(Bu), 0.0);
  }
}

}  // namespace slosh::testing
