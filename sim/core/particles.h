// Particle state as structure-of-arrays, tank frame, SI units.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

namespace slosh {

// Wall particles take part in the pressure solve; dummy particles behind them only complete the
// number density of the particles near the wall.
enum class Kind : std::uint8_t { Fluid = 0, Wall = 1, Dummy = 2, Solid = 3 };

struct ParticleState {
  Eigen::Matrix2Xd x;  // m
  Eigen::Matrix2Xd v;  // m/s
  Eigen::VectorXd p;   // Pa
  Eigen::VectorXd n;   // number density (Eq. 4)
  std::vector<Kind> kind;
  Eigen::VectorXd spacing;  // m, the particle's own size (solid may be finer than l0)
  Eigen::VectorXd stress;   // Pa, von Mises stress of solid particles, 0 elsewhere
  Eigen::VectorXi broken;   // broken bonds per particle, 0 elsewhere

  Eigen::Index size() const { return x.cols(); }
  void resize(Eigen::Index count) {
    x.setZero(2, count);
    v.setZero(2, count);
    p.setZero(count);
    n.setZero(count);
    kind.assign(static_cast<std::size_t>(count), Kind::Fluid);
    spacing.setZero(count);
    stress.setZero(count);
    broken.setZero(count);
  }
};

// into's particle new_of_old[i] = from's particle i, every field (new_of_old: a permutation of
// 0 .. size - 1; into is resized to fit)
inline void permute_particles(const ParticleState& from, const std::vector<int>& new_of_old,
                              ParticleState& into) {
  if (into.size() != from.size()) into.resize(from.size());
  for (Eigen::Index i = 0; i < from.size(); ++i) {
    const int k = new_of_old[static_cast<std::size_t>(i)];
    into.x.col(k) = from.x.col(i);
    into.v.col(k) = from.v.col(i);
    into.p[k] = from.p[i];
    into.n[k] = from.n[i];
    into.kind[static_cast<std::size_t>(k)] = from.kind[static_cast<std::size_t>(i)];
    into.spacing[k] = from.spacing[i];
    into.stress[k] = from.stress[i];
    into.broken[k] = from.broken[i];
  }
}

// The same particles in a random order (std::shuffle with the seed): the order sloshing leaves
// after a few seconds, for the tests and benches of the orderings.
inline ParticleState shuffled_particles(const ParticleState& s, unsigned seed) {
  std::vector<int> order(static_cast<std::size_t>(s.size()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  std::vector<int> new_of_old(order.size());  // out's k-th particle is s's order[k]-th
  for (std::size_t k = 0; k < order.size(); ++k)
    new_of_old[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
  ParticleState out;
  permute_particles(s, new_of_old, out);
  return out;
}

}  // namespace slosh
