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

void pcg_multiply(const CsrView& A, const double* x, double* y) {
#pragma omp parallel for schedule(static) if (A.rows >= kParallelRows)
  for (int i = 0; i < A.rows; ++i) {
    double s = 0;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) s += A.val[k] * x[A.col[k]];
    y[i] = s;
  }
}

}  // namespace slosh
