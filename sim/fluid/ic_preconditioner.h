// Modified incomplete Cholesky factorisation without fill, MIC(0), as the preconditioner of CG
// for the pressure Poisson equation (Gustafsson 1978, "A class of first order factorization
// methods", BIT 18; relaxed form: Axelsson & Lindskog 1986, Numer. Math. 48):
//   A ~ M = L D L^T, L unit lower triangular with the pattern of A's lower part, D diagonal,
//   from the IKJ elimination of A restricted to A's pattern; each update that would fall outside
//   the pattern (fill) is dropped and, times omega, taken off the diagonal instead, so that
//   M's row sums equal A's (omega = 1). For the Laplacian this brings the condition number from
//   O(h^-2) (IC(0)) down towards O(h^-1), so the iteration count grows about sqrt(2) per halving
//   of the spacing instead of 2. omega < 1 blends towards IC(0) (omega = 0) and keeps the pivots
//   away from zero; a pivot below sigma a_ii is replaced by a_ii (Bridson 2008, "Fluid simulation
//   for computer graphics", section 4.3.5).
// Works on compressed rows with ascending columns (a symmetric matrix in Eigen's column-major
// storage reads as such) in the rows' own order. Given two blocks of rows that share no entry
// (the PPE's halves, then the band that couples them), the factorisation and the triangular
// solves treat the two blocks on two threads; each row's arithmetic is the same on any number
// of threads, so the result is bitwise the same.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/fluid/pcg.h"
#include "sim/io/state_io.h"

namespace slosh {

struct IcOptions {
  double omega = 0.97;  // share of the dropped fill moved onto the diagonal
  double sigma = 0.25;  // smallest pivot, as a share of the matrix's diagonal
};

class IcPreconditioner {
 public:
  explicit IcPreconditioner(IcOptions options = {}) : opt_(options) {}
  // Factorises A (symmetric positive definite, full storage, ascending columns in each row). Rows
  // [0, left_end) and [left_end, right_end) are taken as blocks that share no entry where A's
  // pattern confirms it (else the whole is one block).
  void compute(const CsrView& A, int left_end, int right_end);
  void compute(const CsrView& A) { compute(A, A.rows, A.rows); }
  // z = M^-1 r
  void apply(const double* r, double* z) const;
  int rows() const { return n_; }
  // the factor, for checkpoints; load checks the arrays against each other (throws through r)
  void save(StateWriter& w) const;
  void load(StateReader& r);

 private:
  void transpose_lower();  // ucol_, uval_ from lcol_, lval_
  // eliminates rows [first, end) with work_[scratch], where_[scratch]; false on a bad diagonal
  bool factor_rows(const CsrView& A, int first, int end, int scratch);
  void forward(const double* r, double* z, int first, int end) const;  // L y = r
  void backward(double* z, int first, int end) const;                  // L^T z = y / D

  IcOptions opt_;
  int n_ = 0;
  int left_end_ = 0, right_end_ = 0;  // the two blocks' rows: [0, left_end_), [.., right_end_)
  int bad_row_[2] = {-1, -1};         // the row that failed, by block
  std::vector<int> lptr_, lcol_;      // strictly lower part of L, by rows
  std::vector<double> lval_;          // its entries l_ik
  std::vector<int> uptr_, ucol_;      // L^T by rows (the strictly upper part of A's pattern)
  std::vector<double> uval_;          // its entries l_ki
  std::vector<double> inv_d_;         // 1 / d_i
  std::vector<double> work_[2];       // a row of the elimination, by column (one for each block)
  std::vector<int> where_[2];         // column -> the row whose pattern holds it
};

// The factor of an earlier matrix applied to a later one whose rows are mostly the same particles
// in another order: row i takes the factored matrix's row old_row[i], or, where that is -1 (the
// particle was no unknown then), the inverse of its diagonal. Q^T M^-1 Q + D^-1 on those rows:
// symmetric positive definite. One step's particles move little, so the old factor
// preconditions the new matrix nearly as well as its own would.
class CarriedIc {
 public:
  CarriedIc(const IcPreconditioner& factor, const CsrView& A, const std::vector<int>& old_row);
  void apply(const double* r, double* z) const;

 private:
  const IcPreconditioner& factor_;
  const std::vector<int>& old_row_;
  std::vector<double> inv_diag_;  // of A's rows without an old row (0 elsewhere)
  mutable std::vector<double> r_old_, z_old_;
};

// Preconditioned CG on A x = b from the x given, until |b - A x| <= tolerance |b|; the sums run in
// a fixed order (bitwise the same on any number of threads).
PcgResult ic_pcg(const CsrView& A, const IcPreconditioner& M, const Eigen::VectorXd& b,
                 Eigen::VectorXd& x, double tolerance, int max_iterations);
PcgResult ic_pcg(const CsrView& A, const CarriedIc& M, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                 double tolerance, int max_iterations);

}  // namespace slosh
