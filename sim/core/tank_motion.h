// Forced roll of the tank, Eq. 32 of Yang et al. (2018): theta = theta_max sin(2 pi t / T) about
// the bottom mid-point. The solver works in the tank frame, where the roll appears as body forces
// (docs/DESIGN.md section 2): gravity rotated into the tank frame, centrifugal, Coriolis and Euler
// terms
//   a_x = -g sin(theta) + thetadot^2 x + 2 thetadot v_y + thetaddot y
//   a_y = -g cos(theta) + thetadot^2 y - 2 thetadot v_x - thetaddot x
// with (x, y) relative to the pivot.
#pragma once

#include <Eigen/Core>

namespace slosh {

// The body acceleration's coefficients at one time: what acceleration() evaluates per particle,
// with the angle's sine and cosine taken once (a stage evaluates it for every particle).
struct BodyFrame {
  double gx = 0, gy = 0;              // gravity in the tank frame, -g sin(theta), -g cos(theta)
  double w2 = 0, w_twice = 0, a = 0;  // thetadot^2, 2 thetadot, thetaddot
  Eigen::Vector2d pivot{0, 0};
  // as TankMotion::acceleration, to the bit
  Eigen::Vector2d acceleration(const Eigen::Vector2d& x, const Eigen::Vector2d& v) const {
    const Eigen::Vector2d r = x - pivot;
    return {gx + w2 * r.x() + w_twice * v.y() + a * r.y(),
            gy + w2 * r.y() - w_twice * v.x() - a * r.x()};
  }
};

class TankMotion {
 public:
  TankMotion() = default;
  TankMotion(bool moving, double amplitude_deg, double period, double gravity,
             Eigen::Vector2d pivot);

  double theta(double t) const;       // rad, positive counter-clockwise
  double theta_dot(double t) const;   // rad/s
  double theta_ddot(double t) const;  // rad/s^2
  // Body acceleration (m/s^2) at tank-frame position x with tank-frame velocity v.
  Eigen::Vector2d acceleration(double t, const Eigen::Vector2d& x, const Eigen::Vector2d& v) const;
  BodyFrame frame(double t) const;
  const Eigen::Vector2d& pivot() const { return pivot_; }

 private:
  bool moving_ = false;
  double amplitude_ = 0, omega_ = 0, gravity_ = 9.81;
  Eigen::Vector2d pivot_{0, 0};
};

}  // namespace slosh
