#include "sim/fluid/smagorinsky.h"

#include <cmath>

#include "sim/fluid/mps_operators.h"

namespace slosh {

void smagorinsky_stress(const NeighbourList& nl, const std::vector<Kind>& kind,
                        const Eigen::Matrix2Xd& v, double n0, double cs, double delta,
                        SpsField& out) {
  const int count = static_cast<int>(v.cols());
  out.nu_t.setZero(count);
  out.tau.setZero(3, count);
  const double length2 = (cs * delta) * (cs * delta);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    if (kind[i] == Kind::Dummy) continue;
    Eigen::Matrix2d grad = Eigen::Matrix2d::Zero();  // grad(r, c) = d v_r / d x_c
    for (auto nb = nl.inner_begin(i), end = nl.inner_end(i); nb != end; ++nb) {
      if (kind[nb->j] == Kind::Dummy) continue;
      const Eigen::Vector2d dv = (v.col(nb->j) - v.col(i)) * (nb->w / nb->r2);
      grad.col(0) += dv * nb->dx;
      grad.col(1) += dv * nb->dy;
    }
    grad *= kDim / n0;
    const double sxx = grad(0, 0), syy = grad(1, 1), sxy = 0.5 * (grad(0, 1) + grad(1, 0));
    const double s_mag = std::sqrt(2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy));
    const double nu_t = length2 * s_mag;
    out.nu_t[i] = nu_t;
    out.tau.col(i) = 2.0 * nu_t * Eigen::Vector3d(sxx, sxy, syy);
  }
}

Eigen::Vector2d sps_force(const NeighbourList& nl, const std::vector<Kind>& kind, const SpsField& f,
                          int i, double n0) {
  Eigen::Vector2d sum(0, 0);
  for (auto nb = nl.inner_begin(i), end = nl.inner_end(i); nb != end; ++nb) {
    if (kind[nb->j] == Kind::Dummy) continue;
    const Eigen::Vector3d dt = (f.tau.col(nb->j) - f.tau.col(i)) * (nb->w / nb->r2);
    // divergence of the symmetric tensor: (d tau_xx/dx + d tau_xy/dy, d tau_xy/dx + d tau_yy/dy)
    sum.x() += dt[0] * nb->dx + dt[1] * nb->dy;
    sum.y() += dt[1] * nb->dx + dt[2] * nb->dy;
  }
  return kDim / n0 * sum;
}

}  // namespace slosh
