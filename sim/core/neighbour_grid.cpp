#include "sim/core/neighbour_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sim/core/kernel.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define SLOSH_X86_SIMD 1
#endif

namespace slosh {
namespace {

// Weighing entries in place: the kept entries and inner places so far.
struct Weighed {
  std::size_t kept = 0, inner = 0;
};

// Entries [a, n) of e (dx, dy, r2 set): w and w_lap by kernel_weight (kernel.h), each moved up to
// e[done.kept] unless r >= re_lap, and its place written to inner[done.inner] where w > 0
void weigh_scalar(Neighbour* e, std::size_t a, std::size_t n, double re, double re_lap,
                  std::uint32_t* inner, Weighed& done) {
  for (; a < n; ++a) {
    const double r = std::sqrt(e[a].r2);
    if (!(r < re_lap)) continue;
    Neighbour& out = e[done.kept];
    if (done.kept != a) out = e[a];
    out.w = kernel_weight(r, re);
    out.w_lap = kernel_weight(r, re_lap);
    inner[done.inner] = static_cast<std::uint32_t>(done.kept);
    done.inner += static_cast<std::size_t>(out.w > 0);  // the place is written anyway
    ++done.kept;
  }
}

#ifdef SLOSH_X86_SIMD
// four entries at a time (AVX; the x86-64 baseline has SSE2 only, so this one is chosen at run
// time): packed square roots and divisions round as the scalar ones do, so the weights are
// kernel_weight's to the bit. A group with an entry to drop, and all after one, go the scalar way
// (rare: the entries come with r2 just above re_lap^2 at most).
__attribute__((target("avx"))) void weigh_avx(Neighbour* e, std::size_t n, double re, double re_lap,
                                              std::uint32_t* inner, Weighed& done) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d re_v = _mm256_set1_pd(re), re_lap_v = _mm256_set1_pd(re_lap);
  alignas(32) double w[4], w_lap[4];
  std::size_t a = 0;
  for (; a + 4 <= n; a += 4) {
    const __m256d r = _mm256_sqrt_pd(_mm256_set_pd(e[a + 3].r2, e[a + 2].r2, e[a + 1].r2, e[a].r2));
    const __m256d within_lap = _mm256_cmp_pd(r, re_lap_v, _CMP_LT_OQ);
    if (_mm256_movemask_pd(within_lap) != 0xf || done.kept != a) {
      weigh_scalar(e, a, a + 4, re, re_lap, inner, done);
      continue;
    }
    const __m256d positive = _mm256_cmp_pd(r, zero, _CMP_GT_OQ);
    const __m256d w_v = _mm256_and_pd(_mm256_and_pd(positive, _mm256_cmp_pd(r, re_v, _CMP_LT_OQ)),
                                      _mm256_sub_pd(_mm256_div_pd(re_v, r), one));
    _mm256_store_pd(w, w_v);
    _mm256_store_pd(w_lap, _mm256_and_pd(_mm256_and_pd(positive, within_lap),
                                         _mm256_sub_pd(_mm256_div_pd(re_lap_v, r), one)));
    const int in = _mm256_movemask_pd(_mm256_cmp_pd(w_v, zero, _CMP_GT_OQ));
    for (int k = 0; k < 4; ++k) {
      e[a + k].w = w[k];
      e[a + k].w_lap = w_lap[k];
      inner[done.inner] = static_cast<std::uint32_t>(a + k);
      done.inner += static_cast<std::size_t>((in >> k) & 1);
    }
    done.kept += 4;
  }
  weigh_scalar(e, a, n, re, re_lap, inner, done);
}
#endif

}  // namespace

void NeighbourList::set_box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double re,
                            double re_lap, double skin) {
#ifdef SLOSH_X86_SIMD
  avx_ = __builtin_cpu_supports("avx");
#endif
  lo_ = lo;
  re_ = re;
  re_lap_ = std::max(re, re_lap);
  skin_ = std::max(0.0, skin);
  inv_cell_ = kSpan / (re_lap_ + skin_);
  lap2_bound_ = re_lap_ * re_lap_ * (1 + 1e-9);
  nx_ = static_cast<int>(std::ceil((hi.x() - lo.x()) * inv_cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - lo.y()) * inv_cell_)) + 1;
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
}

std::uint64_t NeighbourList::cell_of(double x, double y) const {
  auto cell = [this](double offset) -> std::uint64_t {  // 20 bits; NaN to 0
    const double c = offset / re_lap_;
    return c >= 0 ? static_cast<std::uint64_t>(std::min(c, 1048575.0)) : 0;
  };
  return (cell(y - lo_.y()) << 20) | cell(x - lo_.x());
}

std::size_t NeighbourList::total() const {
  std::size_t n = 0;
  for (const auto& b : blocks_) n += b.used;
  return n;
}

// counting sort of the particles by cell (stable: each cell lists its particles by index)
void NeighbourList::bin(const Eigen::Matrix2Xd& x) {
  const int count_p = static_cast<int>(x.cols());
  particle_cell_.resize(count_p);
  std::fill(cell_start_.begin(), cell_start_.end(), 0);
  for (int i = 0; i < count_p; ++i) {
    const int cx = static_cast<int>(std::floor((x(0, i) - lo_.x()) * inv_cell_));
    const int cy = static_cast<int>(std::floor((x(1, i) - lo_.y()) * inv_cell_));
    if (!(cx >= 0 && cx < nx_ && cy >= 0 && cy < ny_))
      throw std::runtime_error("particle " + std::to_string(i) + " left the domain at (" +
                               std::to_string(x(0, i)) + ", " + std::to_string(x(1, i)) + ") m");
    particle_cell_[i] = cy * nx_ + cx;
    ++cell_start_[particle_cell_[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(count_p);
  x_cells_.resize(2, count_p);
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < count_p; ++i) {
    const int k = cell_fill_[particle_cell_[i]]++;
    cell_items_[k] = i;
    x_cells_.col(k) = x.col(i);
  }
}

std::size_t NeighbourList::finish_entries(Neighbour* entries, std::size_t n, std::uint32_t* inner,
                                          std::size_t& inner_count) const {
  // r2 < lap2_bound_ lets through a few with r >= re_lap, dropped here; r = 0 stays (j != i)
  Weighed done;
#ifdef SLOSH_X86_SIMD
  if (avx_) weigh_avx(entries, n, re_, re_lap_, inner, done);
#endif
  if (!avx_) weigh_scalar(entries, 0, n, re_, re_lap_, inner, done);
  inner_count = done.inner;
  return done.kept;
}

void NeighbourList::index_block(int block) {
  const int count_p = static_cast<int>(first_.size());
  const int i0 = block * kBlock, i1 = std::min(count_p, i0 + kBlock);
  const Block& b = blocks_[block];
  for (int i = i0; i < i1; ++i) {
    const int k = i - i0;
    first_[i] = b.entries.data() + b.start[k];
    last_[i] = b.entries.data() + b.start[k + 1];
    inner_first_[i] = b.inner.data() + b.inner_start[k];
    inner_last_[i] = b.inner.data() + b.inner_start[k + 1];
    cand_first_[i] = b.candidates.data() + b.cand_start[k];
    cand_last_[i] = b.candidates.data() + b.cand_start[k + 1];
  }
}

// the candidates of one block's particles, each sorted by j, and their lists
void NeighbourList::search_block(const Eigen::Matrix2Xd& x, int block, SearchScratch& scratch) {
  const int count_p = static_cast<int>(x.cols());
  const int i0 = block * kBlock, i1 = std::min(count_p, i0 + kBlock);
  const double reach = re_lap_ + skin_, re2 = reach * reach;
  Block& out = blocks_[block];
  std::vector<Candidate>& found = scratch.found;
  std::vector<std::uint64_t>& keys = scratch.keys;
  std::size_t used = 0, used_cand = 0, used_inner = 0;
  for (int i = i0; i < i1; ++i) {
    const double xi = x(0, i), yi = x(1, i);
    const int c = particle_cell_[i];
    const int cx = c % nx_, cy = c / nx_;
    const int ox0 = std::max(cx - kSpan, 0), ox1 = std::min(cx + kSpan, nx_ - 1);
    const int oy0 = std::max(cy - kSpan, 0), oy1 = std::min(cy + kSpan, ny_ - 1);
    std::size_t candidates = 0;
    for (int oy = oy0; oy <= oy1; ++oy)
      candidates += cell_start_[oy * nx_ + ox1 + 1] - cell_start_[oy * nx_ + ox0];
    if (found.size() < candidates) found.resize(2 * candidates);
    // the cells of a row are adjacent in cell order: one range per row; every candidate
    // is written and the count moves on only for one in reach (no branch to mispredict)
    std::size_t n = 0;
    for (int oy = oy0; oy <= oy1; ++oy) {
      const int k1 = cell_start_[oy * nx_ + ox1 + 1];
      for (int k = cell_start_[oy * nx_ + ox0]; k < k1; ++k) {
        const double dx = x_cells_(0, k) - xi, dy = x_cells_(1, k) - yi;
        const double r2 = dx * dx + dy * dy;
        Candidate& f = found[n];
        f.j = cell_items_[k];
        f.dx = dx;
        f.dy = dy;
        f.r2 = r2;
        n += static_cast<std::size_t>((r2 < re2) & (f.j != i));
      }
    }
    // sorted by j through 8-byte keys (j, place in found): insertion sort, as the rows' ranges
    // come nearly in order
    keys.resize(n);
    for (std::size_t a = 0; a < n; ++a)
      keys[a] = (static_cast<std::uint64_t>(found[a].j) << 32) | a;
    for (std::size_t a = 1; a < n; ++a) {
      const std::uint64_t key = keys[a];
      std::size_t b = a;
      for (; b > 0 && keys[b - 1] > key; --b) keys[b] = keys[b - 1];
      keys[b] = key;
    }
    if (out.candidates.size() < used_cand + n) out.candidates.resize(2 * (used_cand + n));
    if (out.entries.size() < used + n) out.entries.resize(2 * (used + n));
    if (out.inner.size() < used_inner + n) out.inner.resize(2 * (used_inner + n));
    int* const cand = out.candidates.data() + used_cand;
    Neighbour* const first = out.entries.data() + used;
    std::size_t live = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const Candidate& f = found[keys[a] & 0xffffffffu];
      cand[a] = f.j;
      Neighbour& nb = first[live];
      nb.j = f.j;
      nb.dx = f.dx;
      nb.dy = f.dy;
      nb.r2 = f.r2;
      live += static_cast<std::size_t>(f.r2 < lap2_bound_);
    }
    std::size_t inner_n = 0;
    out.cand_start[i - i0 + 1] = used_cand += n;
    out.start[i - i0 + 1] = used +=
        finish_entries(first, live, out.inner.data() + used_inner, inner_n);
    out.inner_start[i - i0 + 1] = used_inner += inner_n;
  }
  out.used = used;
  index_block(block);
}

// the lists of one block's particles from their candidates at x, where moved_ says something
// changed since the last build or refresh; the others are copied
void NeighbourList::refresh_block(const Eigen::Matrix2Xd& x, int block) {
  const int count_p = static_cast<int>(first_.size());
  const int i0 = block * kBlock, i1 = std::min(count_p, i0 + kBlock);
  Block& b = blocks_[block];
  char changed[kBlock];
  bool any = false;
  for (int k = 0; k < i1 - i0; ++k) {
    bool moved = moved_[i0 + k] != 0;
    for (std::size_t a = b.cand_start[k]; a < b.cand_start[k + 1] && !moved; ++a)
      moved = moved_[b.candidates[a]] != 0;
    changed[k] = moved;
    any = any || moved;
  }
  if (!any) return;
  const std::size_t most = b.cand_start[i1 - i0];  // no list is longer than its candidates
  if (b.spare.size() < most) b.spare.resize(2 * most);
  if (b.inner_spare.size() < most) b.inner_spare.resize(2 * most);
  std::size_t used = 0, used_inner = 0, old_begin = 0, old_inner_begin = 0;
  for (int k = 0; k < i1 - i0; ++k) {
    const std::size_t old_end = b.start[k + 1], old_inner_end = b.inner_start[k + 1];
    Neighbour* const first = b.spare.data() + used;
    std::uint32_t* const inner = b.inner_spare.data() + used_inner;
    std::size_t n = 0, inner_n = 0;
    if (!changed[k]) {
      n = old_end - old_begin;
      inner_n = old_inner_end - old_inner_begin;
      std::copy(b.entries.data() + old_begin, b.entries.data() + old_end, first);
      std::copy(b.inner.data() + old_inner_begin, b.inner.data() + old_inner_end, inner);
    } else {
      const int i = i0 + k;
      const double xi = x(0, i), yi = x(1, i);
      for (std::size_t a = b.cand_start[k]; a < b.cand_start[k + 1]; ++a) {
        const int j = b.candidates[a];
        Neighbour& nb = first[n];
        nb.j = j;
        nb.dx = x(0, j) - xi;
        nb.dy = x(1, j) - yi;
        nb.r2 = nb.dx * nb.dx + nb.dy * nb.dy;
        n += static_cast<std::size_t>(nb.r2 < lap2_bound_);
      }
      n = finish_entries(first, n, inner, inner_n);
    }
    b.start[k + 1] = used += n;
    b.inner_start[k + 1] = used_inner += inner_n;
    old_begin = old_end;
    old_inner_begin = old_inner_end;
  }
  b.entries.swap(b.spare);
  b.inner.swap(b.inner_spare);
  b.used = used;
  index_block(block);
}

void NeighbourList::build(const Eigen::Matrix2Xd& x) {
  bin(x);
  const int count_p = static_cast<int>(x.cols());
  const int block_count = (count_p + kBlock - 1) / kBlock;
  blocks_.resize(block_count);
  first_.resize(count_p);
  last_.resize(count_p);
  inner_first_.resize(count_p);
  inner_last_.resize(count_p);
  cand_first_.resize(count_p);
  cand_last_.resize(count_p);
  for (auto& b : blocks_) {
    b.cand_start.assign(kBlock + 1, 0);
    b.start.assign(kBlock + 1, 0);
    b.inner_start.assign(kBlock + 1, 0);
  }
#pragma omp parallel
  {
    SearchScratch scratch;
#pragma omp for schedule(dynamic)
    for (int b = 0; b < block_count; ++b) search_block(x, b, scratch);
  }
  x_built_ = x;
  x_seen_ = x;
  ++builds_;
}

bool NeighbourList::within_skin(const Eigen::Matrix2Xd& x) const {
  if (!(skin_ > 0 && x_built_.cols() == x.cols())) return false;
  const int count_p = static_cast<int>(x.cols());
  double moved2 = 0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
  for (int i = 0; i < count_p; ++i)
    moved2 = std::max(moved2, (x.col(i) - x_built_.col(i)).squaredNorm());
  return 4 * moved2 < skin_ * skin_;
}

bool NeighbourList::update(const Eigen::Matrix2Xd& x) {
  if (within_skin(x)) {
    refresh(x);
    return false;
  }
  build(x);
  return true;
}

bool NeighbourList::update_candidates(const Eigen::Matrix2Xd& x) {
  if (within_skin(x)) return false;
  build(x);
  return true;
}

void NeighbourList::refresh(const Eigen::Matrix2Xd& x) {
  const int count_p = static_cast<int>(first_.size());
  moved_.resize(count_p);
  // bitwise: an unmoved pair's recomputed values would be the same bits
  for (int i = 0; i < count_p; ++i)
    moved_[i] = std::memcmp(x.col(i).data(), x_seen_.col(i).data(), 2 * sizeof(double)) != 0;
  const int block_count = static_cast<int>(blocks_.size());
#pragma omp parallel for schedule(dynamic)
  for (int b = 0; b < block_count; ++b) refresh_block(x, b);
  for (int i = 0; i < count_p; ++i)
    if (moved_[i]) x_seen_.col(i) = x.col(i);
}

}  // namespace slosh
