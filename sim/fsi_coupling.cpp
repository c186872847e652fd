#include "fsi_coupling.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace slosh {

SolidCoupling::SolidCoupling(const SolidDesc& desc, double l0, std::vector<int> markers,
                             const ParticleState& s)
    : solid_(desc, desc.spacing_ratio * l0), markers_(std::move(markers)), marker_volume_(l0 * l0) {
  const auto X = solid_.x0();
  const double radius = 2.0 * std::max(solid_.dx(), solid_.dy());
  off_.assign(1, 0);
  for (int m : markers_) {
    const Eigen::Vector2d xm = s.x.col(m);
    // linear MLS: phi_k = w_k p_k^T M^-1 e0, p_k = (1, X_k - x_m), exact for affine fields
    std::vector<int> near;
    std::vector<double> w;
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (Eigen::Index k = 0; k < X.cols(); ++k) {
      const double r = (X.col(k) - xm).norm();
      if (r >= radius) continue;
      const double wk = std::pow(1 - r / radius, 2);
      const Eigen::Vector3d p(1, X(0, k) - xm.x(), X(1, k) - xm.y());
      M += wk * p * p.transpose();
      near.push_back(static_cast<int>(k));
      w.push_back(wk);
    }
    Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
    if (near.size() < 3 || lu.rank() < 3)
      throw std::invalid_argument("solid too thin for its marker particles");
    const Eigen::Vector3d c = lu.solve(Eigen::Vector3d(1, 0, 0));
    for (std::size_t q = 0; q < near.size(); ++q) {
      const int k = near[q];
      const Eigen::Vector3d p(1, X(0, k) - xm.x(), X(1, k) - xm.y());
      idx_.push_back(k);
      phi_.push_back(w[q] * p.dot(c));
    }
    off_.push_back(static_cast<int>(idx_.size()));
  }
  solid_.set_damping(desc.damping);
  v_avg_.setZero(2, solid_.size());
  a_ext_.setZero(2, solid_.size());
  force_.setZero(2, solid_.size());
}

void SolidCoupling::place_markers(ParticleState& s) const {
  const auto x = solid_.x();
  for (std::size_t m = 0; m < markers_.size(); ++m) {
    Eigen::Vector2d xm(0, 0), vm(0, 0);
    for (int q = off_[m]; q < off_[m + 1]; ++q) {
      xm += phi_[q] * x.col(idx_[q]);
      vm += phi_[q] * v_avg_.col(idx_[q]);
    }
    s.x.col(markers_[m]) = xm;
    s.v.col(markers_[m]) = vm;
  }
}

int SolidCoupling::advance(double t, double dt, const Eigen::Matrix2Xd& grad_p,
                           const TankMotion& motion) {
  force_.setZero();
  for (std::size_t m = 0; m < markers_.size(); ++m) {
    const Eigen::Vector2d f = -marker_volume_ * grad_p.col(static_cast<Eigen::Index>(m));
    for (int q = off_[m]; q < off_[m + 1]; ++q) force_.col(idx_[q]) += phi_[q] * f;
  }
  const auto x = solid_.x();
  const auto v = solid_.v();
  const double inv_mass = 1.0 / solid_.particle_mass();
  for (Eigen::Index k = 0; k < solid_.size(); ++k)
    a_ext_.col(k) = motion.acceleration(t, x.col(k), v.col(k)) + inv_mass * force_.col(k);
  return solid_.advance(dt, a_ext_, &v_avg_);
}

}  // namespace slosh
