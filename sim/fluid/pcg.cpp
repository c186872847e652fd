#include "sim/fluid/pcg.h"

#include <algorithm>
#include <vector>

namespace slosh {
namespace {

// Loops over at least this many rows run on the threads; below it the fork costs more.
constexpr int kParallelRows = 4096;
// Dot products sum fixed chunks of this many rows, then the chunks in order.
constexpr int kDotChunk = 1024;

}  // namespace

double pcg_dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(a.size());
  const int chunks = (n + kDotChunk - 1) / kDotChunk;
  std::vector<double> part(static_cast<std::size_t>(chunks), 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
  for (int c = 0; c < chunks; ++c) {
    const int lo = c * kDotChunk, hi = std::min(n, lo + kDotChunk);
    double s = 0;
    for (int i = lo; i < hi; ++i) s += a[i] * b[i];
    part[static_cast<std::size_t>(c)] = s;
  }
  double s = 0;
  for (double v : part) s += v;
  return s;
}

double pcg_multiply_dot(const CsrView& A, const double* p, double* q) {
  const int n = A.rows;
  const int chunks = (n + kDotChunk - 1) / kDotChunk;
  std::vector<double> part(static_cast<std::size_t>(chunks), 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
  for (int c = 0; c < chunks; ++c) {
    const int lo = c * kDotChunk, hi = std::min(n, lo + kDotChunk);
    double s = 0;
    for (int i = lo; i < hi; ++i) {
      double row = 0;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) row += A.val[k] * p[A.col[k]];
      q[i] = row;
      s += p[i] * row;
    }
    part[static_cast<std::size_t>(c)] = s;
  }
  double s = 0;
  for (double v : part) s += v;
  return s;
}

double pcg_update(double alpha, const Eigen::VectorXd& p, const Eigen::VectorXd& q,
                  Eigen::VectorXd& x, Eigen::VectorXd& r) {
  const int n = static_cast<int>(r.size());
  const int chunks = (n + kDotChunk - 1) / kDotChunk;
  std::vector<double> part(static_cast<std::size_t>(chunks), 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
  for (int c = 0; c < chunks; ++c) {
    const int lo = c * kDotChunk, hi = std::min(n, lo + kDotChunk);
    double s = 0;
    for (int i = lo; i < hi; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      s += r[i] * r[i];
    }
    part[static_cast<std::size_t>(c)] = s;
  }
  double s = 0;
  for (double v : part) s += v;
  return s;
}

}  // namespace slosh
