#include "neighbour_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kernel.h"

namespace slosh {

void NeighbourList::set_box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double re,
                            double re_lap, double skin) {
  lo_ = lo;
  re_ = re;
  re_lap_ = std::max(re, re_lap);
  skin_ = std::max(0.0, skin);
  inv_cell_ = 1.0 / (re_lap_ + skin_);
  nx_ = static_cast<int>(std::ceil((hi.x() - lo.x()) * inv_cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - lo.y()) * inv_cell_)) + 1;
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
}

void NeighbourList::build(const Eigen::Matrix2Xd& x) {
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
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < count_p; ++i) cell_items_[cell_fill_[particle_cell_[i]]++] = i;

  // two passes (count, then fill) so the CSR arrays are written without locks
  offsets_.assign(count_p + 1, 0);
  const double reach = re_lap_ + skin_, re2 = reach * reach;
  auto visit = [&](int i, auto&& emit) {
    const int c = particle_cell_[i];
    const int cx = c % nx_, cy = c / nx_;
    for (int oy = std::max(cy - 1, 0); oy <= std::min(cy + 1, ny_ - 1); ++oy)
      for (int ox = std::max(cx - 1, 0); ox <= std::min(cx + 1, nx_ - 1); ++ox) {
        const int cell = oy * nx_ + ox;
        for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
          const int j = cell_items_[k];
          if (j == i) continue;
          const double dx = x(0, j) - x(0, i), dy = x(1, j) - x(1, i);
          const double r2 = dx * dx + dy * dy;
          if (r2 < re2) emit(j, dx, dy, r2);
        }
      }
  };
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count_p; ++i) {
    int n = 0;
    visit(i, [&](int, double, double, double) { ++n; });
    offsets_[i + 1] = n;
  }
  for (int i = 0; i < count_p; ++i) offsets_[i + 1] += offsets_[i];
  entries_.resize(offsets_[count_p]);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count_p; ++i) {
    Neighbour* out = entries_.data() + offsets_[i];
    Neighbour* const first = out;
    visit(i, [&](int j, double dx, double dy, double r2) {
      const double r = std::sqrt(r2);
      *out++ = {j, kernel_weight(r, re_), kernel_weight(r, re_lap_), dx, dy, r2};
    });
    std::sort(first, out, [](const Neighbour& a, const Neighbour& b) { return a.j < b.j; });
  }
  x_built_ = x;
  ++builds_;
}

bool NeighbourList::update(const Eigen::Matrix2Xd& x) {
  if (skin_ > 0 && x_built_.cols() == x.cols()) {
    const int count_p = static_cast<int>(x.cols());
    double moved2 = 0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
    for (int i = 0; i < count_p; ++i)
      moved2 = std::max(moved2, (x.col(i) - x_built_.col(i)).squaredNorm());
    if (4 * moved2 < skin_ * skin_) {
      refresh(x);
      return false;
    }
  }
  build(x);
  return true;
}

void NeighbourList::refresh(const Eigen::Matrix2Xd& x) {
  const int count_p = static_cast<int>(offsets_.size()) - 1;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count_p; ++i)
    for (Neighbour* nb = entries_.data() + offsets_[i]; nb != entries_.data() + offsets_[i + 1];
         ++nb) {
      nb->dx = x(0, nb->j) - x(0, i);
      nb->dy = x(1, nb->j) - x(1, i);
      nb->r2 = nb->dx * nb->dx + nb->dy * nb->dy;
      const double r = std::sqrt(nb->r2);
      nb->w = kernel_weight(r, re_);
      nb->w_lap = kernel_weight(r, re_lap_);
    }
}

}  // namespace slosh
