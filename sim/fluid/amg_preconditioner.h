// Smoothed-aggregation algebraic multigrid (Vanek, Mandel & Brezina 1996, "Algebraic multigrid
// by smoothed aggregation for second and fourth order elliptic problems", Computing 56) used as
// the preconditioner of CG for the pressure Poisson equation.
//   strength:    j is a strong neighbour of i when |a_ij| >= theta sqrt(a_ii a_jj) (their Eq. 3.1)
//   aggregation: the three greedy passes of their section 3 (roots with all strong neighbours
//                free, then attaching the rest to a neighbouring aggregate, then new aggregates)
//   prolongator: P = (I - omega D_F^-1 A_F) P_tent, P_tent piecewise constant on the aggregates
//                (the constant is the Laplacian's near-null space), A_F the matrix with its weak
//                couplings lumped onto the diagonal, omega = 4 / (3 rho), rho <= the Gershgorin
//                bound of D_F^-1 A_F
//   coarse:      Galerkin A_c = P^T A P down to a few hundred unknowns, solved by dense Cholesky
// One V-cycle is the preconditioner: a forward Gauss-Seidel sweep before the coarse correction and
// the backward sweep after it (its adjoint), so the preconditioner is symmetric and CG stays
// valid. The sweeps are hybrid: Gauss-Seidel inside fixed blocks of rows, Jacobi between blocks,
// the blocks set by the level's size only, never by the thread count. Every sum runs in a fixed
// order (dot products over fixed chunks added in order), so the result is bitwise the same on any
// number of threads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Dense>
#include <vector>

#include "sim/fluid/pcg.h"
#include "sim/io/state_io.h"

namespace slosh {

struct CsrMatrix {
  int rows = 0, cols = 0;
  std::vector<int> ptr, col;
  std::vector<double> val;
  CsrView view() const { return {rows, ptr.data(), col.data(), val.data()}; }
};

struct AmgOptions {
  double strength = 0.08;  // theta on the finest level, halved on each coarser one
  int max_coarse = 150;    // unknowns solved directly
  int max_levels = 12;
};

class AmgPreconditioner {
 public:
  explicit AmgPreconditioner(AmgOptions options = {}) : opt_(options) {}
  // Builds the hierarchy for A (symmetric positive definite). A's arrays are used, not copied,
  // as the finest level: they must outlive the calls to apply.
  void setup(const CsrView& A);
  // Replaces the finest matrix by a newer one, keeping the coarse levels built for the matrix
  // given to setup (the V-cycle stays symmetric positive definite with any SPD coarse operator,
  // only its quality fades). previous_row[r]: row r's row in the matrix replaced, -1 for a new
  // unknown (its row of P is empty: the smoother alone sees it); null: the same rows.
  void reset_finest(const CsrView& A, const std::vector<int>* previous_row = nullptr);
  // z = B r, one symmetric V-cycle
  void apply(const double* r, double* z) const;
  // The hierarchy for a checkpoint: the coarse matrices and the prolongators, without the
  // finest matrix (the caller's). After load the next call must be reset_finest with previous
  // rows. load checks every array against the others and throws std::runtime_error (through r)
  // on a mismatch; the smoothers and the coarse factor are rebuilt, as setup builds them.
  void save(StateWriter& w) const;
  void load(StateReader& r);
  int levels() const { return static_cast<int>(levels_.size()); }
  int rows() const { return levels_.empty() ? 0 : levels_[0].view.rows; }
  // unknowns on each level
  std::vector<int> level_rows() const;
  // nonzeros of all levels over those of the finest
  double operator_complexity() const;

 private:
  struct Level {
    CsrMatrix A;     // this level's matrix (the finest level's is the caller's)
    CsrView view;    // A, or the caller's matrix on the finest level
    CsrMatrix P, R;  // prolongator from the next coarser level, R = P^T
    std::vector<double> inv_diag;
    std::vector<int> block;  // row offsets of the hybrid Gauss-Seidel blocks
    mutable Eigen::VectorXd x, b, r, x_old;
  };
  void set_smoother(Level& level) const;
  void factor_coarsest();  // the last level's dense Cholesky
  void vcycle(std::size_t l) const;

  AmgOptions opt_;
  std::vector<Level> levels_;  // the last one is solved by dense Cholesky
  Eigen::LLT<Eigen::MatrixXd> coarse_;
};

// Preconditioned CG on A x = b from the x given, until |b - A x| <= tolerance |b|.
PcgResult amg_pcg(const CsrView& A, const AmgPreconditioner& M, const Eigen::VectorXd& b,
                  Eigen::VectorXd& x, double tolerance, int max_iterations);

}  // namespace slosh
