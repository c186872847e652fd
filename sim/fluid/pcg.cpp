#include "sim/fluid/pcg.h"

#include <algorithm>
#include <vector>

namespace slosh {
namespace {

// Loops over at least this many rows run on the threads; below it the fork costs more.
constexpr int kParallelRows = 4096;
// Dot products sum fixed chunks of this many rows, then the chunks in order.
constexpr int kDotChunk = 1024;

// The sum over rows [0, n) of what chunk(lo, hi) returns for fixed chunks of kDotChunk rows, the
// chunks added in order: the same bits on any number of threads.
template <class Chunk>
double chunked_sum(int n, Chunk chunk) {
  const int chunks = (n + kDotChunk - 1) / kDotChunk;
  // the calling thread's buffer, kept (three sums a CG iteration): the workers write through out,
  // since each thread has a buffer of its own
  thread_local std::vector<double> part;
  part.assign(static_cast<std::size_t>(chunks), 0.0);
  double* const out = part.data();
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
  for (int c = 0; c < chunks; ++c) out[c] = chunk(c * kDotChunk, std::min(n, (c + 1) * kDotChunk));
  double s = 0;
  for (double v : part) s += v;
  return s;
}

}  // namespace

double pcg_dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return chunked_sum(static_cast<int>(a.size()), [&](int lo, int hi) {
    double s = 0;
    for (int i = lo; i < hi; ++i) s += a[i] * b[i];
    return s;
  });
}

double pcg_multiply_dot(const CsrView& A, const double* p, double* q) {
  return chunked_sum(A.rows, [&](int lo, int hi) {
    double s = 0;
    for (int i = lo; i < hi; ++i) {
      double row = 0;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) row += A.val[k] * p[A.col[k]];
      q[i] = row;
      s += p[i] * row;
    }
    return s;
  });
}

double pcg_update(double alpha, const Eigen::VectorXd& p, const Eigen::VectorXd& q,
                  Eigen::VectorXd& x, Eigen::VectorXd& r) {
  return chunked_sum(static_cast<int>(r.size()), [&](int lo, int hi) {
    double s = 0;
    for (int i = lo; i < hi; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      s += r[i] * r[i];
    }
    return s;
  });
}

}  // namespace slosh
