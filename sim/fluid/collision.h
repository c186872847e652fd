// Collision correction after the position update (Yang et al. 2018, Eqs. 28-31, Fig. 2): a pair
// closer than a distance parameter exchanges momentum about its centre-of-mass velocity
// (v_g of Eq. 31) and is moved by dt times the velocity change (Eq. 29). The paper's threshold
// "r_ij < 0.025 l0^2" is ambiguous; the distance is a scene parameter (collision.distance, in l0).
// As in Lee et al. (2011) the exchange acts along the line of centres, only for approaching pairs,
// with restitution e; walls, dummies and solid markers are immovable (infinite mass).
// Against the tank's wall and dummy particles the distance is a separate parameter
// (collision.wall_distance): a fluid particle cannot push a wall particle back, so the wall
// particle alone takes the compression of the pair, and within about 0.75 l0 its number density
// is up by 6 % or more; the PPE then gives it up to tens of kPa, whose gradient throws the
// neighbouring surface particle (p = 0: a jet or a sheet meeting a wall or the roof) off.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/core/neighbour_grid.h"
#include "sim/core/particles.h"

namespace slosh {

struct CollisionSettings {
  double distance = 0.002;       // m, between movable particles and against solid markers
  double wall_distance = 0.002;  // m, against wall and dummy particles
  double restitution = 0.2;
  double dt = 1e-3;  // s
};

// movable[i]: the particle's velocity may change (fluid); kind picks the wall distance; mass[i]
// per particle (kg per m depth, ignored for immovable ones). The pairs come from nl's candidates
// (valid at x: after nl.update(x) or nl.update_candidates(x)), their distances from x; both
// distances must not exceed the lists' radius re_lap. Returns the number of colliding pairs seen.
int collision_correction(const NeighbourList& nl, const std::vector<Kind>& kind,
                         const std::vector<char>& movable, const Eigen::VectorXd& mass,
                         const CollisionSettings& set, Eigen::Matrix2Xd& x, Eigen::Matrix2Xd& v,
                         Eigen::Matrix2Xd& scratch);

}  // namespace slosh
