#include "sim/fluid/pressure_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "sim/fluid/amg_preconditioner.h"
#include "sim/fluid/ic_preconditioner.h"

namespace slosh {
namespace {

// For each row of the next matrix (the particle of each: next), its row in an earlier matrix
// (earlier: the particle of each of its rows), or -1 where the particle had none there.
void rows_in_earlier(const std::vector<int>& earlier, const std::vector<int>& next,
                     std::vector<int>& row_of, std::vector<int>& out) {
  int top = 0;
  for (int i : earlier) top = std::max(top, i + 1);
  for (int i : next) top = std::max(top, i + 1);
  row_of.assign(static_cast<std::size_t>(top), -1);
  for (std::size_t r = 0; r < earlier.size(); ++r) row_of[earlier[r]] = static_cast<int>(r);
  out.resize(next.size());
  for (std::size_t r = 0; r < next.size(); ++r) out[r] = row_of[next[r]];
}

// The checkpointed part that the carrying solvers share: the matrices solved since the
// preconditioner was built and the particle of each row it refers to.
void load_carry(StateReader& r, int particles, const char* solver, int& since,
                std::vector<int>& rows) {
  r(since, rows);
  if (since < 0) r.fail(std::string(solver) + ": negative step count");
  for (int i : rows)
    if (i < 0 || i >= particles) r.fail(std::string(solver) + ": particle index out of range");
}

void require_convergence(const PcgResult& res, const char* solver) {
  if (!res.converged)
    throw std::runtime_error(std::string(solver) + " did not converge: residual " +
                             std::to_string(res.relative_residual) + " after " +
                             std::to_string(res.iterations) + " iterations");
}

class CholmodSolver final : public PressureSolver {
 public:
  void solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
             Eigen::VectorXd& x) override {
    llt_.compute(A);
    if (llt_.info() != Eigen::Success)
      throw std::runtime_error("CHOLMOD factorisation failed (matrix not positive definite?)");
    x = llt_.solve(b);
    iterations_ = 1;
  }
  std::string name() const override { return "cholmod"; }

 private:
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt_;
};

template <class Ordering>
class CgSolver final : public PressureSolver {
 public:
  explicit CgSolver(double tolerance) { cg_.setTolerance(tolerance); }
  void solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
             Eigen::VectorXd& x) override {
    cg_.setMaxIterations(std::max<Eigen::Index>(1000, 4 * A.rows()));
    cg_.compute(A);
    if (cg_.info() != Eigen::Success) throw std::runtime_error("incomplete Cholesky failed");
    x = cg_.solveWithGuess(b, x);
    iterations_ = static_cast<int>(cg_.iterations());
    if (cg_.info() != Eigen::Success)
      throw std::runtime_error("CG did not converge: residual " + std::to_string(cg_.error()) +
                               " after " + std::to_string(cg_.iterations()) + " iterations");
  }
  std::string name() const override { return "cg"; }

 private:
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Ordering>>
      cg_;
};

// CG preconditioned by MIC(0) (ic_preconditioner.h). The factor is computed for every
// refactor-th matrix and carried to those between, each row to its particle's row in the
// factored matrix (set_unknowns).
class MicSolver final : public PressureSolver {
 public:
  MicSolver(double tolerance, int refactor)
      : tolerance_(tolerance), refactor_(std::max(1, refactor)) {}
  void set_blocks(int left_end, int right_end) override {
    left_end_ = left_end;
    right_end_ = right_end;
  }
  void set_unknowns(const std::vector<int>& particle_of) override { next_ = particle_of; }
  void renumber(const std::vector<int>& new_of_old) override {
    for (int& i : factored_) i = new_of_old[static_cast<std::size_t>(i)];
  }
  void solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
             Eigen::VectorXd& x) override {
    if (!A.isCompressed()) throw std::runtime_error("MIC: the matrix must be compressed");
    // symmetric: the column-major arrays are the rows
    const CsrView view{static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(),
                       A.valuePtr()};
    const int max_iterations = std::max(1000, 4 * static_cast<int>(A.rows()));
    const bool known_rows = static_cast<Eigen::Index>(next_.size()) == A.rows();
    const bool carry = known_rows && since_factor_ > 0 && since_factor_ < refactor_ &&
                       static_cast<int>(factored_.size()) == ic_.rows();
    PcgResult res;
    if (!carry) {
      ic_.compute(view, left_end_, right_end_);
      factored_ = known_rows ? next_ : std::vector<int>();
      since_factor_ = 0;
      res = ic_pcg(view, ic_, b, x, tolerance_, max_iterations);
    } else {
      rows_in_earlier(factored_, next_, row_of_, old_row_);
      res = ic_pcg(view, CarriedIc(ic_, view, old_row_), b, x, tolerance_, max_iterations);
    }
    ++since_factor_;
    iterations_ = res.iterations;
    require_convergence(res, "MIC-CG");
  }
  std::string name() const override { return "mic"; }
  void save_state(StateWriter& w) const override {
    w(since_factor_, factored_);
    if (since_factor_ > 0) ic_.save(w);
  }
  void load_state(StateReader& r, int particles) override {
    load_carry(r, particles, "MIC", since_factor_, factored_);
    if (since_factor_ > 0) {
      ic_.load(r);
      if (ic_.rows() != static_cast<int>(factored_.size()))
        r.fail("MIC: a factor of " + std::to_string(ic_.rows()) + " rows for " +
               std::to_string(factored_.size()) + " particles");
    }
  }

 private:
  double tolerance_;
  int refactor_;
  int since_factor_ = 0;
  int left_end_ = -1, right_end_ = -1;  // no blocks
  IcPreconditioner ic_;
  std::vector<int> next_, factored_;  // the particle of each row: next matrix, factored matrix
  std::vector<int> row_of_, old_row_;
};

// CG preconditioned by one smoothed-aggregation V-cycle (amg_preconditioner.h). The hierarchy is
// built for every rebuild-th matrix; in between only the finest level takes the new matrix, the
// rows of P following their particles (set_unknowns).
class AmgSolver final : public PressureSolver {
 public:
  AmgSolver(double tolerance, int rebuild)
      : tolerance_(tolerance), rebuild_(std::max(1, rebuild)) {}
  void set_unknowns(const std::vector<int>& particle_of) override { next_ = particle_of; }
  void renumber(const std::vector<int>& new_of_old) override {
    for (int& i : current_) i = new_of_old[static_cast<std::size_t>(i)];
  }
  void solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
             Eigen::VectorXd& x) override {
    if (!A.isCompressed()) throw std::runtime_error("AMG: the matrix must be compressed");
    // symmetric: the column-major arrays are the rows
    const CsrView view{static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(),
                       A.valuePtr()};
    const bool known_rows = static_cast<Eigen::Index>(next_.size()) == A.rows();
    if (since_setup_ == 0 || since_setup_ >= rebuild_ || !known_rows) {
      amg_.setup(view);
      since_setup_ = 0;
    } else {
      rows_in_earlier(current_, next_, row_of_, previous_);
      amg_.reset_finest(view, &previous_);
    }
    ++since_setup_;
    current_ = known_rows ? next_ : std::vector<int>();
    const int max_iterations = std::max(1000, static_cast<int>(A.rows()));
    const PcgResult res = amg_pcg(view, amg_, b, x, tolerance_, max_iterations);
    iterations_ = res.iterations;
    require_convergence(res, "AMG-CG");
  }
  std::string name() const override { return "amg"; }
  int levels() const override { return amg_.levels(); }
  void save_state(StateWriter& w) const override {
    w(since_setup_, current_);
    if (since_setup_ > 0) amg_.save(w);
  }
  void load_state(StateReader& r, int particles) override {
    load_carry(r, particles, "AMG", since_setup_, current_);
    if (since_setup_ > 0) amg_.load(r);
  }

 private:
  double tolerance_;
  int rebuild_;
  int since_setup_ = 0;
  AmgPreconditioner amg_;
  std::vector<int> next_, current_;  // the particle of each row: next matrix, last matrix
  std::vector<int> row_of_, previous_;
};

}  // namespace

PressureSolverKind resolve_pressure_solver(PressureSolverKind kind, std::size_t ppe_particles) {
  if (kind != PressureSolverKind::Auto) return kind;
  return ppe_particles >= kAmgFromParticles ? PressureSolverKind::Amg : PressureSolverKind::Mic;
}

std::unique_ptr<PressureSolver> make_pressure_solver(PressureSolverKind kind, double cg_tolerance,
                                                     IcOrdering ordering, int interval) {
  kind = resolve_pressure_solver(kind, 0);
  if (kind == PressureSolverKind::Amg) return std::make_unique<AmgSolver>(cg_tolerance, interval);
  if (kind == PressureSolverKind::Mic) return std::make_unique<MicSolver>(cg_tolerance, interval);
  if (kind == PressureSolverKind::Cg) {
    if (ordering == IcOrdering::Amd)
      return std::make_unique<CgSolver<Eigen::AMDOrdering<int>>>(cg_tolerance);
    return std::make_unique<CgSolver<Eigen::NaturalOrdering<int>>>(cg_tolerance);
  }
  return std::make_unique<CholmodSolver>();
}

}  // namespace slosh
