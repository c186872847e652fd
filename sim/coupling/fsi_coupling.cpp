#include "sim/coupling/fsi_coupling.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "sim/io/state_io.h"

namespace slosh {

SolidCoupling::SolidCoupling(const SolidDesc& desc, double l0, std::vector<int> markers,
                             const ParticleState& s, SolidWallContact walls)
    : solid_(desc, desc.spacing_ratio * l0), pred_(solid_), markers_(std::move(markers)) {
  // a quarter spacing: clamped rows (0.45-0.5 spacing from their face) never touch it
  walls.gap = 0.25 * std::min(solid_.dx(), solid_.dy());
  solid_.set_wall_contact(walls);  // pred_ takes it with its copy of solid_ in predict()
  const auto X = solid_.x0();
  radius_ = 2.0 * std::max(solid_.dx(), solid_.dy());
  const auto count = static_cast<Eigen::Index>(markers_.size());
  Xm_.resize(2, count);
  offset_.setZero(2, count);
  off_.assign(1, 0);
  for (Eigen::Index m = 0; m < count; ++m) {
    const Eigen::Vector2d xm = s.x.col(markers_[static_cast<std::size_t>(m)]);
    Xm_.col(m) = xm;
    // stencil: the solid particles within the radius; anchor: the nearest of them
    double best = 1e300;
    int anchor = -1;
    for (Eigen::Index k = 0; k < X.cols(); ++k) {
      const double r = (X.col(k) - xm).norm();
      if (r >= radius_) continue;
      idx_.push_back(static_cast<int>(k));
      if (r < best) {
        best = r;
        anchor = static_cast<int>(k);
      }
    }
    off_.push_back(static_cast<int>(idx_.size()));
    anchor_.push_back(anchor);
  }
  phi_.assign(idx_.size(), 0.0);
  detached_.assign(idx_.size(), 0);
  for (std::size_t m = 0; m < markers_.size(); ++m)
    if (!fit(m)) throw std::invalid_argument("solid too thin for its marker particles");
  // marker cells: each solid particle belongs to the nearest marker in the reference state
  owner_.assign(static_cast<std::size_t>(X.cols()), 0);
  for (Eigen::Index k = 0; k < X.cols(); ++k) {
    double best = 1e300;
    for (std::size_t m = 0; m < markers_.size(); ++m) {
      const double d = (s.x.col(markers_[m]) - X.col(k)).squaredNorm();
      if (d < best) {
        best = d;
        owner_[static_cast<std::size_t>(k)] = static_cast<int>(m);
      }
    }
  }
  // each marker passes on the force on its lattice site, l0^2, spread over its cell's particles
  std::vector<int> in_cell(markers_.size(), 0);
  for (int o : owner_) ++in_cell[static_cast<std::size_t>(o)];
  load_scale_.resize(owner_.size());
  for (std::size_t k = 0; k < owner_.size(); ++k)
    load_scale_[k] =
        l0 * l0 / (in_cell[static_cast<std::size_t>(owner_[k])] * solid_.particle_volume());
  solid_.set_damping(desc.damping);
  a_ext_.setZero(2, solid_.size());
  work_.setZero(2, solid_.size());
  a_p_.setZero(2, solid_.size());
  x_start_.setZero(2, count);
}

bool SolidCoupling::fit(std::size_t m) {
  const auto X = solid_.x0();
  const Eigen::Vector2d xm = Xm_.col(static_cast<Eigen::Index>(m));
  // linear MLS over the stencil's attached particles: phi_k = w_k p_k^T M^-1 e0,
  // p_k = (1, X_k - x_m), exact for affine fields
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  int used = 0;
  for (int q = off_[m]; q < off_[m + 1]; ++q) {
    if (detached_[static_cast<std::size_t>(q)]) continue;
    const int k = idx_[static_cast<std::size_t>(q)];
    const double wk = std::pow(1 - (X.col(k) - xm).norm() / radius_, 2);
    const Eigen::Vector3d p(1, X(0, k) - xm.x(), X(1, k) - xm.y());
    M += wk * p * p.transpose();
    ++used;
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  const bool affine = used >= 3 && lu.rank() >= 3;
  offset_.col(static_cast<Eigen::Index>(m)).setZero();
  if (affine) {
    const Eigen::Vector3d c = lu.solve(Eigen::Vector3d(1, 0, 0));
    for (int q = off_[m]; q < off_[m + 1]; ++q) {
      const std::size_t sq = static_cast<std::size_t>(q);
      const int k = idx_[sq];
      const double wk = std::pow(1 - (X.col(k) - xm).norm() / radius_, 2);
      const Eigen::Vector3d p(1, X(0, k) - xm.x(), X(1, k) - xm.y());
      phi_[sq] = detached_[sq] ? 0.0 : wk * p.dot(c);
    }
    return true;
  }
  // too few attached particles for an affine fit: the marker translates with its anchor
  const int a = anchor_[m];
  for (int q = off_[m]; q < off_[m + 1]; ++q)
    phi_[static_cast<std::size_t>(q)] = idx_[static_cast<std::size_t>(q)] == a ? 1.0 : 0.0;
  offset_.col(static_cast<Eigen::Index>(m)) = xm - X.col(a);
  return false;
}

bool SolidCoupling::detach_torn_stencils() {
  const auto X = solid_.x0();
  const auto x = solid_.x();
  const double slack = 0.5 * solid_.spacing();
  bool any = false;
  for (std::size_t m = 0; m < markers_.size(); ++m) {
    const int a = anchor_[m];
    bool changed = false;
    for (int q = off_[m]; q < off_[m + 1]; ++q) {
      const std::size_t sq = static_cast<std::size_t>(q);
      const int k = idx_[sq];
      if (detached_[sq] || k == a) continue;
      const double now = (x.col(k) - x.col(a)).norm(), ref = (X.col(k) - X.col(a)).norm();
      if (std::abs(now - ref) > slack) {
        detached_[sq] = 1;  // for good, as a broken bond: no flicker in and out
        changed = true;
      }
    }
    if (changed) {
      fit(m);
      any = true;
    }
  }
  return any;
}

Eigen::Vector2d SolidCoupling::interpolate(std::size_t m,
                                           const Eigen::Ref<const Eigen::Matrix2Xd>& f) const {
  Eigen::Vector2d out(0, 0);
  for (int q = off_[m]; q < off_[m + 1]; ++q) out += phi_[q] * f.col(idx_[q]);
  return out;
}

Eigen::Vector2d SolidCoupling::marker_position(std::size_t m,
                                               const Eigen::Ref<const Eigen::Matrix2Xd>& x) const {
  return interpolate(m, x) + offset_.col(static_cast<Eigen::Index>(m));
}

void SolidCoupling::place_markers(ParticleState& s) const {
  for (std::size_t m = 0; m < markers_.size(); ++m) {
    s.x.col(markers_[m]) = marker_position(m, solid_.x());
    s.v.col(markers_[m]) = interpolate(m, solid_.v());
  }
}

int SolidCoupling::predict(double t, double dt, const TankMotion& motion, ParticleState& s,
                           Eigen::Matrix2Xd& v_star) {
  // damage: markers drop the particles torn away from their anchor and start the step where the
  // re-fit puts them (a jump, not a velocity: v* below is the step's own displacement rate)
  if (solid_.broken_bonds() > 0 && detach_torn_stencils()) place_markers(s);
  for (std::size_t m = 0; m < markers_.size(); ++m)
    x_start_.col(static_cast<Eigen::Index>(m)) = s.x.col(markers_[m]);
  {
    const auto x = solid_.x();
    const auto v = solid_.v();
    const BodyFrame body = motion.frame(t);
    for (Eigen::Index k = 0; k < solid_.size(); ++k)
      a_ext_.col(k) = body.acceleration(x.col(k), v.col(k));
  }
  pred_ = solid_;  // copy assignment reuses the allocations
  const int steps = pred_.advance(dt, a_ext_);
  SolidStepCounts done = pred_.step_counts();
  done -= solid_.step_counts();
  predict_counts_ += done;
  for (std::size_t m = 0; m < markers_.size(); ++m) {
    const int i = markers_[m];
    s.x.col(i) = marker_position(m, pred_.x());
    v_star.col(i) = (s.x.col(i) - x_start_.col(static_cast<Eigen::Index>(m))) / dt;
  }
  return steps;
}

void SolidCoupling::reassign_owners() {
  const auto x = solid_.x();
  for (Eigen::Index k = 0; k < x.cols(); ++k) {
    double best = 1e300;
    for (Eigen::Index m = 0; m < x_start_.cols(); ++m) {
      const double d = (x_start_.col(m) - x.col(k)).squaredNorm();
      if (d < best) {
        best = d;
        owner_[static_cast<std::size_t>(k)] = static_cast<int>(m);
      }
    }
  }
}

void SolidCoupling::correct(double dt, const Eigen::Matrix2Xd& grad_p, ParticleState& s) {
  // loose pieces move away from their reference cells: take the marker nearest now
  if (solid_.broken_bonds() > 0) reassign_owners();
  const double inv_rho = 1.0 / solid_.particle_mass() * solid_.particle_volume();
  for (Eigen::Index k = 0; k < solid_.size(); ++k) {
    const auto sk = static_cast<std::size_t>(k);
    a_p_.col(k) = -inv_rho * load_scale_[sk] * grad_p.col(owner_[sk]);
  }
  work_ = a_ext_ + a_p_;
  solid_.take_start_tangent(pred_);  // the predictor's step started where this one starts
  solid_.advance(dt, work_);
  for (std::size_t m = 0; m < markers_.size(); ++m) {
    const int i = markers_[m];
    s.x.col(i) = marker_position(m, solid_.x());
    s.v.col(i) = (s.x.col(i) - x_start_.col(static_cast<Eigen::Index>(m))) / dt;
  }
}

template <class Self, class Archive>
void SolidCoupling::state_fields(Self& self, Archive& a) {
  a(self.off_, self.idx_, self.phi_, self.detached_, self.offset_, self.owner_, self.load_scale_,
    self.x_start_, self.a_ext_, self.a_p_, self.predict_counts_);
}

SolidStepCounts SolidCoupling::step_counts() const {
  SolidStepCounts c = solid_.step_counts();
  c += predict_counts_;
  return c;
}

void SolidCoupling::save_state(StateWriter& w) const {
  solid_.save_state(w);
  state_fields(*this, w);
}

void SolidCoupling::load_state(StateReader& r) {
  solid_.load_state(r);
  state_fields(*this, r);
}

}  // namespace slosh
