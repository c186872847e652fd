// Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad 2003, "Iterative methods for
// sparse linear systems", Algorithm 9.1) on A x = b, A symmetric positive definite in compressed
// rows, M any symmetric positive definite preconditioner with apply(r, z): z = M^-1 r. Stops when
// |r| <= tolerance |b|. Dot products sum fixed chunks of rows in order, so the result is bitwise
// the same on any number of threads.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace slosh {

// Compressed rows; a symmetric matrix in Eigen's column-major storage reads as this directly.
struct CsrView {
  int rows = 0;
  const int* ptr = nullptr;  // rows + 1 offsets
  const int* col = nullptr;
  const double* val = nullptr;
};

struct PcgResult {
  int iterations = 0;
  double relative_residual = 0;
  bool converged = false;
};

// a . b, over fixed chunks of rows added in order
double pcg_dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
// q = A p, and p . q as pcg_dot sums it: one pass
double pcg_multiply_dot(const CsrView& A, const double* p, double* q);
// x += alpha p, r -= alpha q, and r . r as pcg_dot sums it: one pass
double pcg_update(double alpha, const Eigen::VectorXd& p, const Eigen::VectorXd& q,
                  Eigen::VectorXd& x, Eigen::VectorXd& r);

// CG from the x given; initial_residual(A, x, b, r) writes r = b - A x (each caller keeps its own
// summation order, on which the iterates depend bitwise).
template <class Preconditioner, class InitialResidual>
PcgResult preconditioned_cg(const CsrView& A, const Preconditioner& M, const Eigen::VectorXd& b,
                            Eigen::VectorXd& x, double tolerance, int max_iterations,
                            InitialResidual initial_residual) {
  const int n = A.rows;
  PcgResult res;
  const double b_norm = std::sqrt(pcg_dot(b, b));
  if (b_norm == 0) {
    x.setZero(n);
    res.converged = true;
    return res;
  }
  Eigen::VectorXd r(n), z(n), p(n), q(n);
  initial_residual(A, x.data(), b.data(), r.data());
  double rr = pcg_dot(r, r);
  const double threshold = tolerance * tolerance * b_norm * b_norm;
  if (rr <= threshold) {
    res.relative_residual = std::sqrt(rr) / b_norm;
    res.converged = true;
    return res;
  }
  M.apply(r.data(), z.data());
  p = z;
  double rz = pcg_dot(r, z);
  while (res.iterations < max_iterations) {
    const double alpha = rz / pcg_multiply_dot(A, p.data(), q.data());
    ++res.iterations;
    rr = pcg_update(alpha, p, q, x, r);
    if (rr <= threshold) {
      res.converged = true;
      break;
    }
    M.apply(r.data(), z.data());
    const double rz_new = pcg_dot(r, z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  res.relative_residual = std::sqrt(rr) / b_norm;
  return res;
}

}  // namespace slosh
