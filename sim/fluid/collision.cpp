#include "sim/fluid/collision.h"

#include <cmath>

namespace slosh {

int collision_correction(const NeighbourList& nl, const std::vector<Kind>& kind,
                         const std::vector<char>& movable, const Eigen::VectorXd& mass,
                         const CollisionSettings& set, Eigen::Matrix2Xd& x, Eigen::Matrix2Xd& v,
                         Eigen::Matrix2Xd& scratch) {
  const int count = static_cast<int>(x.cols());
  const double d2 = set.distance * set.distance;
  const double wall_d2 = set.wall_distance * set.wall_distance;
  scratch.setZero(2, count);
  int pairs = 0;
  // gather: each particle sums its own velocity change, so the loop needs no locks
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (int i = 0; i < count; ++i) {
    if (!movable[i]) continue;
    Eigen::Vector2d dv(0, 0);
    for (const int* c = nl.candidates_begin(i); c != nl.candidates_end(i); ++c) {
      const int j = *c;
      const double dx = x(0, j) - x(0, i), dy = x(1, j) - x(1, i);
      const double r2 = dx * dx + dy * dy;
      const bool wall = kind[j] == Kind::Wall || kind[j] == Kind::Dummy;
      if (r2 >= (wall ? wall_d2 : d2)) continue;
      const Eigen::Vector2d e = Eigen::Vector2d(dx, dy) / std::sqrt(r2);
      const double approach = (v.col(i) - v.col(j)).dot(e);  // > 0: closing in
      if (approach <= 0) continue;
      // share of the relative velocity i gives up: m_j/(m_i+m_j), 1 against an immovable j
      const double share = movable[j] ? mass[j] / (mass[i] + mass[j]) : 1.0;
      dv -= (1.0 + set.restitution) * share * approach * e;
      ++pairs;
    }
    scratch.col(i) = dv;
  }
  for (int i = 0; i < count; ++i) {
    if (!movable[i]) continue;
    v.col(i) += scratch.col(i);
    x.col(i) += set.dt * scratch.col(i);
  }
  return pairs;
}

}  // namespace slosh
