#include "sim/core/tank_motion.h"

#include <cmath>

namespace slosh {

TankMotion::TankMotion(bool moving, double amplitude_deg, double period, double gravity,
                       Eigen::Vector2d pivot)
    : moving_(moving),
      amplitude_(amplitude_deg * M_PI / 180.0),
      omega_(moving ? 2.0 * M_PI / period : 0.0),
      gravity_(gravity),
      pivot_(pivot) {}

double TankMotion::theta(double t) const {
  return moving_ ? amplitude_ * std::sin(omega_ * t) : 0;
}
double TankMotion::theta_dot(double t) const {
  return moving_ ? amplitude_ * omega_ * std::cos(omega_ * t) : 0;
}
double TankMotion::theta_ddot(double t) const {
  return moving_ ? -amplitude_ * omega_ * omega_ * std::sin(omega_ * t) : 0;
}

BodyFrame TankMotion::frame(double t) const {
  const double th = theta(t), w = theta_dot(t);
  BodyFrame f;
  f.gx = -gravity_ * std::sin(th);
  f.gy = -gravity_ * std::cos(th);
  f.w2 = w * w;
  f.w_twice = 2 * w;
  f.a = theta_ddot(t);
  f.pivot = pivot_;
  return f;
}

Eigen::Vector2d TankMotion::acceleration(double t, const Eigen::Vector2d& x,
                                         const Eigen::Vector2d& v) const {
  return frame(t).acceleration(x, v);
}

}  // namespace slosh
