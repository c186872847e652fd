#include "sim/fluid/ic_preconditioner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slosh {
namespace {

// Loops over at least this many rows run on the threads; below it the fork costs more.
constexpr int kParallelRows = 4096;

// r = b - (A x)
void residual(const CsrView& A, const double* x, const double* b, double* r) {
#pragma omp parallel for schedule(static) if (A.rows >= kParallelRows)
  for (int i = 0; i < A.rows; ++i) {
    double s = 0;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) s += A.val[k] * x[A.col[k]];
    r[i] = b[i] - s;
  }
}

}  // namespace

void IcPreconditioner::compute(const CsrView& A, int left_end, int right_end) {
  const int n = A.rows;
  n_ = n;
  lptr_.assign(static_cast<std::size_t>(n) + 1, 0);
  uptr_.assign(static_cast<std::size_t>(n) + 1, 0);
  bool blocks_hold = 0 <= left_end && left_end <= right_end && right_end <= n;
  for (int i = 0; i < n; ++i) {
    int lower = 0, upper = 0;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
      const int j = A.col[k];
      lower += j < i;
      upper += j > i;
      // the left block's rows reach no right one (nor, A being symmetric, the right's a left one)
      if (i < left_end && j >= left_end && j < right_end) blocks_hold = false;
    }
    lptr_[i + 1] = lptr_[i] + lower;
    uptr_[i + 1] = uptr_[i] + upper;
  }
  // one block when they do not hold or one is empty: the same factor, on one thread
  const bool split = blocks_hold && 0 < left_end && left_end < right_end;
  left_end_ = split ? left_end : n;
  right_end_ = split ? right_end : n;
  lcol_.resize(static_cast<std::size_t>(lptr_[n]));
  lval_.resize(lcol_.size());
  ucol_.resize(static_cast<std::size_t>(uptr_[n]));
  uval_.resize(ucol_.size());
  inv_d_.assign(static_cast<std::size_t>(n), 0.0);
  for (auto& w : work_) w.assign(static_cast<std::size_t>(n), 0.0);
  for (auto& w : where_) w.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    int lo = lptr_[i], up = uptr_[i];
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
      const int j = A.col[k];
      if (j < i)
        lcol_[lo++] = j;
      else if (j > i)
        ucol_[up++] = j;
    }
  }
  // the blocks' rows use only their own block's rows above them; the band's come after both
  bool failed[2] = {false, false};
#pragma omp parallel for schedule(static, 1) if (split)
  for (int block = 0; block < 2; ++block)
    failed[block] =
        !factor_rows(A, block == 0 ? 0 : left_end_, block == 0 ? left_end_ : right_end_, block);
  if (failed[0] || failed[1] || !factor_rows(A, right_end_, n, 0))
    throw std::runtime_error("incomplete Cholesky: non-positive diagonal in row " +
                             std::to_string(failed[0]   ? bad_row_[0]
                                            : failed[1] ? bad_row_[1]
                                                        : bad_row_[0]));
  transpose_lower();  // L^T by rows from L itself, so that M = L D L^T is exactly symmetric
}

bool IcPreconditioner::factor_rows(const CsrView& A, int first, int end, int scratch) {
  std::vector<double>& work = work_[scratch];
  std::vector<int>& where = where_[scratch];
  // IKJ elimination row by row; uval_ holds the eliminated rows' upper parts u_kj meanwhile
  for (int i = first; i < end; ++i) {
    double diag = 0;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
      const int j = A.col[k];
      work[j] += A.val[k];
      where[j] = i;
      if (j == i) diag += A.val[k];
    }
    if (!(diag > 0)) {
      bad_row_[scratch] = i;
      return false;
    }
    double dropped = 0;
    for (int e = lptr_[i]; e < lptr_[i + 1]; ++e) {
      const int k = lcol_[e];
      const double l = work[k] * inv_d_[k];
      lval_[e] = l;
      for (int f = uptr_[k]; f < uptr_[k + 1]; ++f) {
        const int j = ucol_[f];
        const double u = l * uval_[f];
        const bool inside = where[j] == i;  // without a branch: it is taken at random
        work[j] -= inside ? u : 0.0;
        dropped += inside ? 0.0 : u;
      }
    }
    double pivot = work[i] - opt_.omega * dropped;
    if (!(pivot >= opt_.sigma * diag)) pivot = diag;
    inv_d_[i] = 1.0 / pivot;
    for (int f = uptr_[i]; f < uptr_[i + 1]; ++f) uval_[f] = work[ucol_[f]];
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) work[A.col[k]] = 0;
  }
  return true;
}

void IcPreconditioner::transpose_lower() {
  uptr_.assign(static_cast<std::size_t>(n_) + 1, 0);
  for (int c : lcol_) ++uptr_[static_cast<std::size_t>(c) + 1];
  for (int i = 0; i < n_; ++i) uptr_[i + 1] += uptr_[i];
  ucol_.resize(lcol_.size());
  uval_.resize(lval_.size());
  std::vector<int> next(uptr_.begin(), uptr_.end() - 1);
  for (int i = 0; i < n_; ++i)
    for (int e = lptr_[i]; e < lptr_[i + 1]; ++e) {
      const int at = next[static_cast<std::size_t>(lcol_[e])]++;
      ucol_[at] = i;
      uval_[at] = lval_[e];
    }
}

namespace {

// Each row's sum over four partial sums (a fixed order): one chain of dependent additions per row
// would set the pace of the sweep.
double row_sum(const int* col, const double* val, int lo, int hi, const double* v) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int e = lo;
  for (; e + 3 < hi; e += 4) {
    s0 += val[e] * v[col[e]];
    s1 += val[e + 1] * v[col[e + 1]];
    s2 += val[e + 2] * v[col[e + 2]];
    s3 += val[e + 3] * v[col[e + 3]];
  }
  for (; e < hi; ++e) s0 += val[e] * v[col[e]];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

void IcPreconditioner::forward(const double* r, double* z, int first, int end) const {
  const int* lc = lcol_.data();
  const double* lv = lval_.data();
  for (int i = first; i < end; ++i) z[i] = r[i] - row_sum(lc, lv, lptr_[i], lptr_[i + 1], z);
}

void IcPreconditioner::backward(double* z, int first, int end) const {
  const int* uc = ucol_.data();
  const double* uv = uval_.data();
  for (int i = end - 1; i >= first; --i)
    z[i] = z[i] * inv_d_[i] - row_sum(uc, uv, uptr_[i], uptr_[i + 1], z);
}

void IcPreconditioner::apply(const double* r, double* z) const {
  // L y = r, then L^T z = y / D: the blocks at once, the band after them on the way down and
  // before them on the way up
  const bool split = left_end_ < n_;
#pragma omp parallel for schedule(static, 1) if (split)
  for (int block = 0; block < 2; ++block)
    forward(r, z, block == 0 ? 0 : left_end_, block == 0 ? left_end_ : right_end_);
  forward(r, z, right_end_, n_);
  backward(z, right_end_, n_);
#pragma omp parallel for schedule(static, 1) if (split)
  for (int block = 0; block < 2; ++block)
    backward(z, block == 0 ? 0 : left_end_, block == 0 ? left_end_ : right_end_);
}

void IcPreconditioner::save(StateWriter& w) const {
  w(n_, left_end_, right_end_, lptr_, lcol_, lval_, uptr_, ucol_, uval_, inv_d_);
}

void IcPreconditioner::load(StateReader& r) {
  r(n_, left_end_, right_end_, lptr_, lcol_, lval_, uptr_, ucol_, uval_, inv_d_);
  const auto n = static_cast<std::size_t>(std::max(n_, 0));
  if (n_ < 0 || lptr_.size() != n + 1 || uptr_.size() != n + 1 || inv_d_.size() != n)
    r.fail("MIC: factor arrays of the wrong size");
  if (left_end_ < 0 || left_end_ > right_end_ || right_end_ > n_)
    r.fail("MIC: blocks out of range");
  auto check = [&](const std::vector<int>& ptr, const std::vector<int>& col,
                   const std::vector<double>& val) {
    if (ptr[0] != 0 || ptr[n] != static_cast<int>(col.size()) || col.size() != val.size())
      r.fail("MIC: factor rows of the wrong size");
    for (std::size_t i = 0; i < n; ++i)
      if (ptr[i] > ptr[i + 1]) r.fail("MIC: factor rows out of order");
    for (int c : col)
      if (c < 0 || c >= n_) r.fail("MIC: factor column out of range");
  };
  check(lptr_, lcol_, lval_);
  check(uptr_, ucol_, uval_);
  for (auto& w : work_) w.assign(n, 0.0);
  for (auto& w : where_) w.assign(n, -1);
}

CarriedIc::CarriedIc(const IcPreconditioner& factor, const CsrView& A,
                     const std::vector<int>& old_row)
    : factor_(factor),
      old_row_(old_row),
      inv_diag_(static_cast<std::size_t>(A.rows), 0.0),
      r_old_(static_cast<std::size_t>(factor.rows()), 0.0),
      z_old_(static_cast<std::size_t>(factor.rows()), 0.0) {
  if (static_cast<int>(old_row.size()) != A.rows)
    throw std::logic_error("carried MIC: a row map of the wrong size");
  for (int i = 0; i < A.rows; ++i) {
    if (old_row[i] >= factor.rows()) throw std::logic_error("carried MIC: row out of range");
    if (old_row[i] >= 0) continue;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
      if (A.col[k] == i) inv_diag_[i] = 1.0 / A.val[k];
  }
}

void CarriedIc::apply(const double* r, double* z) const {
  // the factored matrix's rows that no row maps to take r = 0
  std::fill(r_old_.begin(), r_old_.end(), 0.0);
  const int n = static_cast<int>(old_row_.size());
  for (int i = 0; i < n; ++i)
    if (old_row_[i] >= 0) r_old_[old_row_[i]] = r[i];
  factor_.apply(r_old_.data(), z_old_.data());
  for (int i = 0; i < n; ++i) z[i] = old_row_[i] >= 0 ? z_old_[old_row_[i]] : r[i] * inv_diag_[i];
}

PcgResult ic_pcg(const CsrView& A, const IcPreconditioner& M, const Eigen::VectorXd& b,
                 Eigen::VectorXd& x, double tolerance, int max_iterations) {
  return preconditioned_cg(A, M, b, x, tolerance, max_iterations, residual);
}

PcgResult ic_pcg(const CsrView& A, const CarriedIc& M, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                 double tolerance, int max_iterations) {
  return preconditioned_cg(A, M, b, x, tolerance, max_iterations, residual);
}

}  // namespace slosh
