// Cell-linked list over a fixed box and neighbour lists: all j != i with r < re_lap, plus those
// within a skin beyond it (a Verlet list), whose weights are zero. The skin lets a list be reused
// while the particles move less than half of it; each list is sorted by j, so the operators sum
// the same nonzero terms in the same order whatever the skin.
//
// The lists are stored in blocks of kBlock consecutive particles (one contiguous array each), so
// a search fills every block in one pass on any thread without knowing its size first. A refresh
// recomputes only the pairs of which one particle moved since the last refresh: the tank's wall
// and dummy particles do not move in its frame, and between two uses in a step often only a few
// particles move (the collision correction).
#pragma once

#include <Eigen/Core>
#include <cstdint>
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
  // begin() and end() point into the blocks: a move keeps them valid, a copy would not
  NeighbourList() = default;
  NeighbourList(const NeighbourList&) = delete;
  NeighbourList& operator=(const NeighbourList&) = delete;
  NeighbourList(NeighbourList&&) = default;
  NeighbourList& operator=(NeighbourList&&) = default;

  // Box [lo, hi] must contain every particle; cells are re_lap + skin wide (re <= re_lap, skin
  // >= 0, all in m). Throws std::runtime_error naming the particle when one lies outside.
  void set_box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double re, double re_lap,
               double skin = 0);
  void build(const Eigen::Matrix2Xd& x);
  // Recomputes distances and weights of the listed pairs after small moves (no search); pairs
  // whose two particles sit bitwise where the last build or refresh saw them are kept as they are.
  void refresh(const Eigen::Matrix2Xd& x);
  // Makes the list exact at x: a refresh while every particle is within skin/2 of where the last
  // build saw it (no pair within re_lap can be missing then), else a build. True if it rebuilt.
  bool update(const Eigen::Matrix2Xd& x);
  long builds() const { return builds_; }
  // A point's cell of side re_lap (the list's radius without the skin) from the box's corner, row
  // by row: a numbering of the particles by it keeps a search's candidates nearly in index order,
  // which the lists' sort by j then hardly has to change, and does not depend on the skin.
  std::uint64_t cell_of(double x, double y) const;

  // neighbours of i: [begin(i), end(i))
  const Neighbour* begin(int i) const { return first_[i]; }
  const Neighbour* end(int i) const { return last_[i]; }
  int count(int i) const { return static_cast<int>(last_[i] - first_[i]); }
  std::size_t total() const;

 private:
  static constexpr int kBlock = 256;  // particles per block of lists
  struct Candidate {
    int j;
    double dx, dy, r2;
  };
  struct SearchScratch {
    std::vector<Candidate> found;
    std::vector<std::uint64_t> keys;
  };
  // one block's lists: entries[start[k], start[k + 1]) of its k-th particle; entries only grows
  // (its tail past used is left over from earlier searches)
  struct Block {
    std::vector<Neighbour> entries;
    std::vector<std::size_t> start;
    std::size_t used = 0;
  };
  void bin(const Eigen::Matrix2Xd& x);
  void search_block(const Eigen::Matrix2Xd& x, int block, SearchScratch& scratch);

  Eigen::Vector2d lo_{0, 0};
  double re_ = 0, re_lap_ = 0, skin_ = 0, inv_cell_ = 0;
  long builds_ = 0;
  bool avx_ = false;                   // the CPU runs AVX: weights four at a time
  Eigen::Matrix2Xd x_built_, x_seen_;  // positions at the last build, at the last build or refresh
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_, cell_fill_, cell_items_, particle_cell_;
  Eigen::Matrix2Xd x_cells_;  // positions in cell order (cell_items_), read by the search
  std::vector<char> moved_;
  std::vector<Block> blocks_;
  std::vector<const Neighbour*> first_, last_;
};

}  // namespace slosh
