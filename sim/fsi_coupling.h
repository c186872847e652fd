// Two-way fluid-structure coupling (Yang et al. 2018, Sec. 2.3 and Fig. 1). The fluid sees each
// solid through marker particles on the fluid lattice (Kind::Solid in the fluid state, spacing l0):
// they take part in the pressure solve as fluid (FSI step 1), and the pressure force on them,
// F_m = -V_m grad p_m (Eq. 22's pressure term, V_m = l0^2), goes to the solid's own, finer
// particles, which then advance with their elastic forces in sub-steps (FSI step 2). The markers
// follow the solid's time-averaged motion through fixed moving-least-squares weights (linear, so a
// rigid motion of the solid moves the markers rigidly); the same weights carry the force back, so
// force and momentum pass between the two without loss.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "elastic_solid.h"
#include "particles.h"
#include "tank_motion.h"

namespace slosh {

class SolidCoupling {
 public:
  // markers: indices of this solid's marker particles in s (their positions are the reference).
  SolidCoupling(const SolidDesc& desc, double l0, std::vector<int> markers, const ParticleState& s);

  // Marker positions and velocities from the solid (x = sum phi x_k, v = sum phi v_avg_k).
  void place_markers(ParticleState& s) const;
  // grad_p: 2 x markers, the pressure gradient (Pa/m) at each marker. Advances the solid by dt
  // (sub-stepped) under pressure, gravity and the tank's fictitious forces; returns the sub-steps.
  int advance(double t, double dt, const Eigen::Matrix2Xd& grad_p, const TankMotion& motion);

  const ElasticSolid& solid() const { return solid_; }
  const std::vector<int>& markers() const { return markers_; }

 private:
  ElasticSolid solid_;
  std::vector<int> markers_;
  double marker_volume_;
  // CSR: marker m interpolates from solid particles idx_[off_[m] .. off_[m+1]) with weights phi_
  std::vector<int> off_, idx_;
  std::vector<double> phi_;
  Eigen::Matrix2Xd v_avg_, a_ext_, force_;
};

}  // namespace slosh
