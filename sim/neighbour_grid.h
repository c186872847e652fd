// Cell-linked list over a fixed box and neighbour lists in CSR form: all j != i with r < re_lap,
// plus those within a skin beyond it (a Verlet list), whose weights are zero. The skin lets a list
// be reused while the particles move less than half of it; each list is sorted by j, so the
// operators sum the same nonzero terms in the same order whatever the skin.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace slosh {

struct Neighbour {
  int j;
  double w;       // kernel weight w(r_ij) with the small radius (number density, gradient)
  double w_lap;   // kernel weight with the Laplacian radius (= the list's radius)
  double dx, dy;  // x_j - x_i
  double r2;      // |x_j - x_i|^2
};

class NeighbourList {
 public:
  // Box [lo, hi] must contain every particle; cells are re_lap + skin wide (re <= re_lap, skin
  // >= 0, all in m). Throws std::runtime_error naming the particle when one lies outside.
  void set_box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double re, double re_lap,
               double skin = 0);
  void build(const Eigen::Matrix2Xd& x);
  // Recomputes distances and weights of the listed pairs after small moves (no search).
  void refresh(const Eigen::Matrix2Xd& x);
  // Makes the list exact at x: a refresh while every particle is within skin/2 of where the last
  // build saw it (no pair within re_lap can be missing then), else a build. True if it rebuilt.
  bool update(const Eigen::Matrix2Xd& x);
  long builds() const { return builds_; }

  // neighbours of i: [begin(i), end(i))
  const Neighbour* begin(int i) const { return entries_.data() + offsets_[i]; }
  const Neighbour* end(int i) const { return entries_.data() + offsets_[i + 1]; }
  int count(int i) const { return offsets_[i + 1] - offsets_[i]; }
  std::size_t total() const { return entries_.size(); }

 private:
  Eigen::Vector2d lo_{0, 0};
  double re_ = 0, re_lap_ = 0, skin_ = 0, inv_cell_ = 0;
  long builds_ = 0;
  Eigen::Matrix2Xd x_built_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_, cell_fill_, cell_items_, particle_cell_;
  std::vector<int> offsets_;
  std::vector<Neighbour> entries_;
};

}  // namespace slosh
