#include "sim/fluid/amg_preconditioner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slosh {
namespace {

// Loops over at least this many rows run on the threads; below it the fork costs more.
constexpr int kParallelRows = 4096;

int block_count(int rows) {
  return std::clamp(rows / 1024, 1, 64);
}

// r = b - A x
void residual(const CsrView& A, const double* x, const double* b, double* r) {
#pragma omp parallel for schedule(static) if (A.rows >= kParallelRows)
  for (int i = 0; i < A.rows; ++i) {
    double s = b[i];
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) s -= A.val[k] * x[A.col[k]];
    r[i] = s;
  }
}

// y = P x (add: y += P x)
void multiply_rect(const CsrMatrix& P, const double* x, double* y, bool add) {
#pragma omp parallel for schedule(static) if (P.rows >= kParallelRows)
  for (int i = 0; i < P.rows; ++i) {
    double s = 0;
    for (int k = P.ptr[i]; k < P.ptr[i + 1]; ++k) s += P.val[k] * x[P.col[k]];
    y[i] = add ? y[i] + s : s;
  }
}

CsrMatrix transpose(const CsrMatrix& M) {
  CsrMatrix T;
  T.rows = M.cols;
  T.cols = M.rows;
  T.ptr.assign(static_cast<std::size_t>(T.rows) + 1, 0);
  for (int c : M.col) ++T.ptr[static_cast<std::size_t>(c) + 1];
  for (int i = 0; i < T.rows; ++i) T.ptr[i + 1] += T.ptr[i];
  T.col.resize(M.col.size());
  T.val.resize(M.val.size());
  std::vector<int> next(T.ptr.begin(), T.ptr.end() - 1);
  for (int i = 0; i < M.rows; ++i)
    for (int k = M.ptr[i]; k < M.ptr[i + 1]; ++k) {
      const int at = next[static_cast<std::size_t>(M.col[k])]++;
      T.col[at] = i;
      T.val[at] = M.val[k];
    }
  return T;
}

// C = A B (Gustavson's row-by-row product); columns of each row in ascending order
template <class MA, class MB>
CsrMatrix product(const MA& A, int a_rows, const MB& B, int b_cols) {
  CsrMatrix C;
  C.rows = a_rows;
  C.cols = b_cols;
  C.ptr.assign(static_cast<std::size_t>(a_rows) + 1, 0);
  std::vector<int> marker(static_cast<std::size_t>(b_cols), -1);
  std::vector<double> acc(static_cast<std::size_t>(b_cols), 0.0);
  std::vector<int> row_cols;
  for (int i = 0; i < a_rows; ++i) {
    row_cols.clear();
    for (int ka = A.ptr[i]; ka < A.ptr[i + 1]; ++ka) {
      const int m = A.col[ka];
      const double a = A.val[ka];
      for (int kb = B.ptr[m]; kb < B.ptr[m + 1]; ++kb) {
        const int j = B.col[kb];
        if (marker[j] != i) {
          marker[j] = i;
          acc[j] = 0;
          row_cols.push_back(j);
        }
        acc[j] += a * B.val[kb];
      }
    }
    std::sort(row_cols.begin(), row_cols.end());
    for (int j : row_cols) {
      C.col.push_back(j);
      C.val.push_back(acc[j]);
    }
    C.ptr[static_cast<std::size_t>(i) + 1] = static_cast<int>(C.col.size());
  }
  return C;
}

// (C + C^T) / 2 for a structurally symmetric C with sorted rows: the Galerkin product's rounding
// leaves it a few ulps off symmetric, and a symmetric preconditioner needs it exact
void symmetrise(CsrMatrix& C) {
  const CsrMatrix T = transpose(C);  // rows come out sorted, with C's pattern
  for (std::size_t k = 0; k < C.val.size(); ++k) C.val[k] = 0.5 * (C.val[k] + T.val[k]);
}

// The strong couplings, the aggregates and the smoothed prolongator of one level (see header).
CsrMatrix prolongator(const CsrView& A, double theta, int& coarse_rows) {
  const int n = A.rows;
  std::vector<double> diag(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
      if (A.col[k] == i) diag[i] += A.val[k];
  std::vector<char> strong(static_cast<std::size_t>(A.ptr[n]), 0);
  for (int i = 0; i < n; ++i)
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
      const int j = A.col[k];
      strong[k] = j != i && A.val[k] * A.val[k] >= theta * theta * diag[i] * diag[j];
    }
  // aggregation: pass 1, a root whose strong neighbours are all free takes them
  std::vector<int> agg(static_cast<std::size_t>(n), -1);
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    bool free = true, any = false;
    for (int k = A.ptr[i]; k < A.ptr[i + 1] && free; ++k)
      if (strong[k]) {
        any = true;
        free = agg[A.col[k]] < 0;
      }
    if (!free || !any) continue;
    agg[i] = count;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
      if (strong[k]) agg[A.col[k]] = count;
    ++count;
  }
  // pass 2: the rest join the aggregate of their strongest neighbour from pass 1
  const std::vector<int> first(agg);
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    double best = 0;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
      if (strong[k] && first[A.col[k]] >= 0 && std::abs(A.val[k]) > best) {
        best = std::abs(A.val[k]);
        agg[i] = first[A.col[k]];
      }
  }
  // pass 3: what is left with a strong neighbour forms new aggregates with its free neighbours
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    bool any = false;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) any = any || strong[k];
    if (!any) continue;  // isolated: left to the smoother
    agg[i] = count;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
      if (strong[k] && agg[A.col[k]] < 0) agg[A.col[k]] = count;
    ++count;
  }
  coarse_rows = count;
  // filtered matrix: weak couplings lumped onto the diagonal; omega from the Gershgorin bound
  std::vector<double> diag_f(diag);
  double rho = 0;
  for (int i = 0; i < n; ++i) {
    double off = 0;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
      if (A.col[k] == i) continue;
      if (strong[k])
        off += std::abs(A.val[k]);
      else
        diag_f[i] += A.val[k];
    }
    if (!(diag_f[i] > 0)) diag_f[i] = diag[i];
    rho = std::max(rho, (diag_f[i] + off) / diag_f[i]);
  }
  const double omega = 4.0 / (3.0 * rho);
  // P = (I - omega D_F^-1 A_F) P_tent, row by row
  CsrMatrix P;
  P.rows = n;
  P.cols = count;
  P.ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> where(static_cast<std::size_t>(count), -1);
  std::vector<int> row_cols;
  std::vector<double> row_vals;
  for (int i = 0; i < n; ++i) {
    row_cols.clear();
    row_vals.clear();
    auto add = [&](int c, double v) {
      if (c < 0) return;
      if (where[c] < 0) {
        where[c] = static_cast<int>(row_cols.size());
        row_cols.push_back(c);
        row_vals.push_back(0.0);
      }
      row_vals[static_cast<std::size_t>(where[c])] += v;
    };
    const double s = omega / diag_f[i];
    add(agg[i], 1.0 - s * diag_f[i]);
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
      if (strong[k]) add(agg[A.col[k]], -s * A.val[k]);
    for (std::size_t e = 0; e < row_cols.size(); ++e) {
      where[row_cols[e]] = -1;
      if (row_vals[e] == 0) continue;
      P.col.push_back(row_cols[e]);
      P.val.push_back(row_vals[e]);
    }
    P.ptr[static_cast<std::size_t>(i) + 1] = static_cast<int>(P.col.size());
  }
  return P;
}

}  // namespace

void AmgPreconditioner::set_smoother(Level& level) const {
  const CsrView& A = level.view;
  level.inv_diag.assign(static_cast<std::size_t>(A.rows), 0.0);
  for (int i = 0; i < A.rows; ++i) {
    double d = 0;
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
      if (A.col[k] == i) d += A.val[k];
    if (!(d > 0))
      throw std::runtime_error("AMG: non-positive diagonal in row " + std::to_string(i));
    level.inv_diag[i] = 1.0 / d;
  }
  const int blocks = block_count(A.rows);
  level.block.resize(static_cast<std::size_t>(blocks) + 1);
  for (int b = 0; b <= blocks; ++b)
    level.block[b] = static_cast<int>(static_cast<long>(A.rows) * b / blocks);
  level.x.resize(A.rows);
  level.b.resize(A.rows);
  level.r.resize(A.rows);
  level.x_old.resize(A.rows);
}

void AmgPreconditioner::setup(const CsrView& A) {
  levels_.clear();
  levels_.emplace_back();
  levels_[0].view = A;
  double theta = opt_.strength;
  while (true) {
    Level& fine = levels_.back();
    const int n = fine.view.rows;
    if (n <= opt_.max_coarse || static_cast<int>(levels_.size()) >= opt_.max_levels) break;
    int nc = 0;
    CsrMatrix P = prolongator(fine.view, theta, nc);
    if (nc == 0 || nc > 0.8 * n) break;  // no useful coarsening: solve this level directly
    CsrMatrix R = transpose(P);
    const CsrMatrix AP = product(fine.view, n, P, nc);
    CsrMatrix Ac = product(R, nc, AP, nc);
    symmetrise(Ac);
    fine.P = std::move(P);
    fine.R = std::move(R);
    set_smoother(fine);
    levels_.emplace_back();
    levels_.back().A = std::move(Ac);
    levels_.back().view = levels_.back().A.view();
    theta *= 0.5;
  }
  factor_coarsest();
}

void AmgPreconditioner::factor_coarsest() {
  Level& last = levels_.back();
  const CsrView& C = last.view;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(C.rows, C.rows);
  for (int i = 0; i < C.rows; ++i)
    for (int k = C.ptr[i]; k < C.ptr[i + 1]; ++k) dense(i, C.col[k]) += C.val[k];
  coarse_.compute(dense);
  if (coarse_.info() != Eigen::Success)
    throw std::runtime_error("AMG: coarsest matrix (" + std::to_string(C.rows) +
                             " unknowns) is not positive definite");
  last.x.resize(C.rows);
  last.b.resize(C.rows);
}

void AmgPreconditioner::reset_finest(const CsrView& A, const std::vector<int>* previous_row) {
  if (levels_.size() < 2) {
    setup(A);
    return;
  }
  Level& L = levels_[0];
  if (previous_row) {
    if (static_cast<int>(previous_row->size()) != A.rows)
      throw std::invalid_argument("AMG: reset_finest needs one previous row for each row");
    CsrMatrix P;
    P.rows = A.rows;
    P.cols = L.P.cols;
    P.ptr.assign(static_cast<std::size_t>(A.rows) + 1, 0);
    for (int r = 0; r < A.rows; ++r) {
      const int old = (*previous_row)[r];
      if (old >= 0) {
        P.col.insert(P.col.end(), L.P.col.begin() + L.P.ptr[old],
                     L.P.col.begin() + L.P.ptr[old + 1]);
        P.val.insert(P.val.end(), L.P.val.begin() + L.P.ptr[old],
                     L.P.val.begin() + L.P.ptr[old + 1]);
      }
      P.ptr[static_cast<std::size_t>(r) + 1] = static_cast<int>(P.col.size());
    }
    L.P = std::move(P);
    L.R = transpose(L.P);
  } else if (A.rows != L.view.rows) {
    throw std::invalid_argument("AMG: reset_finest needs a matrix of the same size");
  }
  L.view = A;
  set_smoother(L);
}

namespace {

void put_csr(StateWriter& w, const CsrMatrix& M) {
  w(M.rows, M.cols, M.ptr, M.col, M.val);
}

void get_csr(StateReader& r, CsrMatrix& M, const char* what) {
  r(M.rows, M.cols, M.ptr, M.col, M.val);
  const auto bad = [&](const std::string& why) { r.fail(std::string("AMG ") + what + ": " + why); };
  if (M.rows < 0 || M.cols < 0 || M.ptr.size() != static_cast<std::size_t>(M.rows) + 1)
    bad("row offsets do not match its size");
  if (M.ptr.front() != 0 || static_cast<std::size_t>(M.ptr.back()) != M.col.size() ||
      M.col.size() != M.val.size())
    bad("entry count does not match its offsets");
  for (int i = 0; i < M.rows; ++i)
    if (M.ptr[i] > M.ptr[i + 1]) bad("row offsets decrease");
  for (int c : M.col)
    if (c < 0 || c >= M.cols) bad("column out of range");
}

}  // namespace

void AmgPreconditioner::save(StateWriter& w) const {
  const int count = levels();
  w(count);
  for (int l = 0; l < count; ++l) {
    const Level& L = levels_[static_cast<std::size_t>(l)];
    if (l > 0) put_csr(w, L.A);
    if (l + 1 < count) put_csr(w, L.P);
  }
}

void AmgPreconditioner::load(StateReader& r) {
  int count = 0;
  r(count);
  if (count < 0 || count > opt_.max_levels) r.fail("AMG: " + std::to_string(count) + " levels");
  levels_.assign(static_cast<std::size_t>(count), Level());
  for (int l = 0; l < count; ++l) {
    Level& L = levels_[static_cast<std::size_t>(l)];
    if (l > 0) {
      get_csr(r, L.A, "coarse matrix");
      const int above = levels_[static_cast<std::size_t>(l) - 1].P.cols;
      if (L.A.rows != L.A.cols || L.A.rows != above) r.fail("AMG: coarse matrix of the wrong size");
      L.view = L.A.view();
    }
    if (l + 1 < count) {
      get_csr(r, L.P, "prolongator");
      if (l > 0 && L.P.rows != L.A.rows) r.fail("AMG: prolongator of the wrong size");
      L.R = transpose(L.P);
    }
  }
  try {
    for (int l = 1; l + 1 < count; ++l) set_smoother(levels_[static_cast<std::size_t>(l)]);
    if (count > 1) {
      // the finest matrix comes with the next reset_finest; its rows are P's
      levels_[0].view = CsrView{levels_[0].P.rows, nullptr, nullptr, nullptr};
      factor_coarsest();
    } else {
      levels_.clear();
    }
  } catch (const std::runtime_error& e) {
    levels_.clear();
    r.fail(e.what());
  }
}

// x = B b on level l, b in levels_[l].b, x into levels_[l].x
void AmgPreconditioner::vcycle(std::size_t l) const {
  const Level& L = levels_[l];
  if (l + 1 == levels_.size()) {
    L.x = coarse_.solve(L.b);
    return;
  }
  const CsrView& A = L.view;
  const double* b = L.b.data();
  double* x = L.x.data();
  const double* dinv = L.inv_diag.data();
  const int blocks = static_cast<int>(L.block.size()) - 1;
  // forward hybrid Gauss-Seidel from x = 0: couplings outside the block (and ahead) read 0
#pragma omp parallel for schedule(static) if (A.rows >= kParallelRows)
  for (int blk = 0; blk < blocks; ++blk) {
    const int lo = L.block[blk], hi = L.block[blk + 1];
    for (int i = lo; i < hi; ++i) {
      double s = b[i];
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
        const int j = A.col[k];
        if (j >= lo && j < i) s -= A.val[k] * x[j];
      }
      x[i] = s * dinv[i];
    }
  }
  residual(A, x, b, L.r.data());
  const Level& C = levels_[l + 1];
  multiply_rect(L.R, L.r.data(), C.b.data(), false);
  vcycle(l + 1);
  multiply_rect(L.P, C.x.data(), x, true);
  // backward hybrid Gauss-Seidel, the adjoint of the forward sweep: couplings outside the
  // block read the values from before the sweep
  L.x_old = L.x;
  const double* x_old = L.x_old.data();
#pragma omp parallel for schedule(static) if (A.rows >= kParallelRows)
  for (int blk = 0; blk < blocks; ++blk) {
    const int lo = L.block[blk], hi = L.block[blk + 1];
    for (int i = hi - 1; i >= lo; --i) {
      double s = b[i];
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
        const int j = A.col[k];
        if (j == i) continue;
        s -= A.val[k] * (j >= lo && j < hi ? x[j] : x_old[j]);
      }
      x[i] = s * dinv[i];
    }
  }
}

void AmgPreconditioner::apply(const double* r, double* z) const {
  const Level& L = levels_[0];
  L.b = Eigen::Map<const Eigen::VectorXd>(r, L.view.rows);
  vcycle(0);
  Eigen::Map<Eigen::VectorXd>(z, L.view.rows) = L.x;
}

std::vector<int> AmgPreconditioner::level_rows() const {
  std::vector<int> rows;
  for (const Level& L : levels_) rows.push_back(L.view.rows);
  return rows;
}

double AmgPreconditioner::operator_complexity() const {
  if (levels_.empty()) return 0;
  double all = 0;
  for (const Level& L : levels_) all += L.view.ptr[L.view.rows];
  return all / levels_[0].view.ptr[levels_[0].view.rows];
}

PcgResult amg_pcg(const CsrView& A, const AmgPreconditioner& M, const Eigen::VectorXd& b,
                  Eigen::VectorXd& x, double tolerance, int max_iterations) {
  return preconditioned_cg(A, M, b, x, tolerance, max_iterations, residual);
}

}  // namespace slosh
