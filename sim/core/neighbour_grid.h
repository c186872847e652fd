// Cell-linked list over a fixed box and neighbour lists: for each particle i all j != i with
// r_ij < re_lap, sorted by j, with distances and weights, and within them the entries with
// w_ij > 0 (r_ij < re) as a list of their own ("inner"), for the operators of the small radius.
// Both hold exactly the pairs in range, whatever the skin, so the operators sum the same terms in
// the same order with any skin.
//
// A search (build) finds the candidates of each particle: every j within re_lap + skin (a Verlet
// list, indices only). While the particles move less than half the skin from where the last
// search saw them, no pair within re_lap can be missing from the candidates, and an update
// (refresh) only recomputes the lists from them: the lists of the particles of which neither the
// particle nor a candidate moved since the last build or refresh are kept as they are (the
// tank's wall and dummy particles do not move in its frame, and between two uses in a step often
// only a few particles move: the collision correction).
//
// The lists are stored in blocks of kBlock consecutive particles (contiguous arrays each), so a
// search or refresh fills every block in one pass on any thread without knowing its size first.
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

// Walks the inner list of one particle: its entries with w > 0, in their order in its list.
class InnerIterator {
 public:
  InnerIterator(const Neighbour* list, const std::uint32_t* at) : list_(list), at_(at) {}
  const Neighbour& operator*() const { return list_[*at_]; }
  const Neighbour* operator->() const { return list_ + *at_; }
  InnerIterator& operator++() {
    ++at_;
    return *this;
  }
  bool operator!=(const InnerIterator& o) const { return at_ != o.at_; }

 private:
  const Neighbour* list_;    // the particle's list
  const std::uint32_t* at_;  // places in it
};

class NeighbourList {
 public:
  // begin() and end() point into the blocks: a move keeps them valid, a copy would not
  NeighbourList() = default;
  NeighbourList(const NeighbourList&) = delete;
  NeighbourList& operator=(const NeighbourList&) = delete;
  NeighbourList(NeighbourList&&) = default;
  NeighbourList& operator=(NeighbourList&&) = default;

  // Box [lo, hi] must contain every particle; cells are (re_lap + skin) / 2 wide (re <= re_lap,
  // skin
  // >= 0, all in m). Throws std::runtime_error naming the particle when one lies outside.
  void set_box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double re, double re_lap,
               double skin = 0);
  void build(const Eigen::Matrix2Xd& x);
  // The lists at x from the last build's candidates (no search), after small moves; the lists of
  // the particles of which neither the particle nor a candidate moved (bitwise) since the last
  // build or refresh are kept as they are.
  void refresh(const Eigen::Matrix2Xd& x);
  // Makes the list exact at x: a refresh while every particle is within skin/2 of where the last
  // build saw it (no pair within re_lap can be missing then), else a build. True if it rebuilt.
  bool update(const Eigen::Matrix2Xd& x);
  // Makes the candidates valid at x, not the lists: nothing while every particle is within
  // skin/2 of where the last build saw it, else a build. True if it rebuilt.
  bool update_candidates(const Eigen::Matrix2Xd& x);
  long builds() const { return builds_; }
  // A point's cell of side re_lap (the list's radius without the skin) from the box's corner, row
  // by row: a numbering of the particles by it keeps a search's candidates nearly in index order,
  // which the lists' sort by j then hardly has to change, and does not depend on the skin.
  std::uint64_t cell_of(double x, double y) const;

  // candidates of i (a superset of its neighbours within re_lap at any x for which the last
  // update or update_candidates held), sorted: [candidates_begin(i), candidates_end(i))
  const int* candidates_begin(int i) const { return cand_first_[i]; }
  const int* candidates_end(int i) const { return cand_last_[i]; }
  // neighbours of i (r < re_lap): [begin(i), end(i))
  const Neighbour* begin(int i) const { return first_[i]; }
  const Neighbour* end(int i) const { return last_[i]; }
  int count(int i) const { return static_cast<int>(last_[i] - first_[i]); }
  // those of them with w > 0 (0 < r < re), in the same order: [inner_begin(i), inner_end(i))
  InnerIterator inner_begin(int i) const { return {first_[i], inner_first_[i]}; }
  InnerIterator inner_end(int i) const { return {first_[i], inner_last_[i]}; }
  std::size_t total() const;

 private:
  static constexpr int kBlock = 64;  // particles per block of lists
  // cells are (re_lap + skin) / kSpan wide: a search scans the 2 kSpan + 1 cells each way around
  // a particle's own (with 2, 6.25 (re_lap + skin)^2 instead of 9 with cells of the full width)
  static constexpr int kSpan = 2;
  struct Candidate {
    int j;
    double dx, dy, r2;
  };
  struct SearchScratch {
    std::vector<Candidate> found;
    std::vector<std::uint64_t> keys;
  };
  // one block's lists, of its k-th particle: candidates[cand_start[k], cand_start[k + 1]),
  // entries[start[k], start[k + 1]) and inner[inner_start[k], inner_start[k + 1]) (places in
  // its entries); the arrays only grow (their tails are left over from earlier searches); the
  // spares are the other buffers, which a refresh fills and then swaps in
  struct Block {
    std::vector<int> candidates;
    std::vector<Neighbour> entries, spare;
    std::vector<std::uint32_t> inner, inner_spare;
    std::vector<std::size_t> cand_start, start, inner_start;
    std::size_t used = 0;
  };
  void bin(const Eigen::Matrix2Xd& x);
  void search_block(const Eigen::Matrix2Xd& x, int block, SearchScratch& scratch);
  void refresh_block(const Eigen::Matrix2Xd& x, int block);
  // every particle is within skin/2 of where the last build saw it (false without a skin)
  bool within_skin(const Eigen::Matrix2Xd& x) const;
  // entries[0, n) with dx, dy, r2 set: their weights, less those with r >= re_lap (the new count
  // is returned), and the places of those with w > 0 in inner (their count in inner_count)
  std::size_t finish_entries(Neighbour* entries, std::size_t n, std::uint32_t* inner,
                             std::size_t& inner_count) const;
  // the particles' pointers into the block's arrays
  void index_block(int block);

  Eigen::Vector2d lo_{0, 0};
  double re_ = 0, re_lap_ = 0, skin_ = 0, inv_cell_ = 0;
  double lap2_bound_ = 0;  // above every r2 whose square root is below re_lap
  long builds_ = 0;
  bool avx_ = false;                   // the CPU runs AVX: weights four at a time
  Eigen::Matrix2Xd x_built_, x_seen_;  // positions at the last build, at the last build or refresh
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_, cell_fill_, cell_items_, particle_cell_;
  Eigen::Matrix2Xd x_cells_;  // positions in cell order (cell_items_), read by the search
  std::vector<char> moved_;
  std::vector<Block> blocks_;
  std::vector<const Neighbour*> first_, last_;
  std::vector<const std::uint32_t*> inner_first_, inner_last_;
  std::vector<const int*> cand_first_, cand_last_;
};

}  // namespace slosh
