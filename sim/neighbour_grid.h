// Cell-linked list over a fixed box and neighbour lists in CSR form (all j != i with r < re).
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
  // Box [lo, hi] must contain every particle; cells are re_lap wide (re <= re_lap). Throws
  // std::runtime_error naming the particle when one lies outside.
  void set_box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double re, double re_lap);
  void build(const Eigen::Matrix2Xd& x);
  // Recomputes distances and weights of the listed pairs after small moves (no search).
  void refresh(const Eigen::Matrix2Xd& x);

  // neighbours of i: [begin(i), end(i))
  const Neighbour* begin(int i) const { return entries_.data() + offsets_[i]; }
  const Neighbour* end(int i) const { return entries_.data() + offsets_[i + 1]; }
  int count(int i) const { return offsets_[i + 1] - offsets_[i]; }
  std::size_t total() const { return entries_.size(); }

 private:
  Eigen::Vector2d lo_{0, 0};
  double re_ = 0, re_lap_ = 0, inv_cell_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_, cell_fill_, cell_items_, particle_cell_;
  std::vector<int> offsets_;
  std::vector<Neighbour> entries_;
};

}  // namespace slosh
