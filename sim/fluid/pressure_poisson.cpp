#include "sim/fluid/pressure_poisson.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/fluid/mps_operators.h"

namespace slosh {

void detect_free_surface(const Eigen::VectorXd& n, const std::vector<Kind>& kind, double threshold,
                         std::vector<char>& surface) {
  const auto count = kind.size();
  surface.assign(count, 0);
  for (std::size_t i = 0; i < count; ++i)
    surface[i] = kind[i] != Kind::Dummy && n[static_cast<Eigen::Index>(i)] < threshold;
}

namespace {

// Dirichlet value of a surface particle: p = 0 holds l0/2 further out, on the free surface, and
// near the surface grad p = rho f (the body force; the fluid's own acceleration is left out), so
// p_s = rho (l0/2) f . m with m the inward normal from the neighbour directions.
void surface_values(const NeighbourList& nl, const ParticleState& s, const Eigen::Matrix2Xd& body,
                    double rho, double offset, const std::vector<char>& surface,
                    Eigen::VectorXd& p_s) {
  const int count = static_cast<int>(s.size());
  p_s.setZero(count);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    if (!surface[i] || (s.kind[i] != Kind::Fluid && s.kind[i] != Kind::Solid)) continue;
    Eigen::Vector2d m(0, 0);  // points from i towards its neighbours' side (inwards)
    for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
      if (nb->w == 0) continue;
      m += Eigen::Vector2d(nb->dx, nb->dy) * (nb->w / std::sqrt(nb->r2));
    }
    const double len = m.norm();
    if (!(len > 0)) continue;
    p_s[i] = rho * offset * std::max(0.0, body.col(i).dot(m / len));
  }
}

// 20 bits a coordinate (a million cells a side); NaN, which the step's check catches, to 0
std::uint64_t cell_index(double offset, double cell) {
  const double c = offset / cell;
  return c >= 0 ? static_cast<std::uint64_t>(std::min(c, 1048575.0)) : 0;
}

// The band of cell columns [first, first + width) around the middle unknown's column: both halves
// of equal size but for half the band, so the two threads share the work evenly.
std::uint64_t band_first(const std::vector<std::uint64_t>& keys, std::uint64_t width) {
  const std::uint64_t middle = keys[keys.size() / 2] >> 44;
  return middle >= width / 2 ? middle - width / 2 : 0;
}

// The unknowns: non-dummy particles off the surface, in cell order when cell > 0 (column of
// cells by column, bottom to top, a cell's particles by index; with a coupling radius the band of
// columns between the halves moved to the end), else in particle order.
void order_unknowns(const ParticleState& s, double cell, double coupling_radius, PpeSystem& sys) {
  const int count = static_cast<int>(s.size());
  auto unknown = [&](int i) { return s.kind[i] != Kind::Dummy && !sys.surface[i]; };
  sys.particle_of.clear();
  if (cell > 0 && count > 0 && count <= 0xffffff) {
    const double x_min = s.x.row(0).minCoeff(), y_min = s.x.row(1).minCoeff();
    sys.order_keys.clear();
    for (int i = 0; i < count; ++i) {
      if (!unknown(i)) continue;
      const std::uint64_t cx = cell_index(s.x(0, i) - x_min, cell);
      const std::uint64_t cy = cell_index(s.x(1, i) - y_min, cell);
      sys.order_keys.push_back((cx << 44) | (cy << 24) | static_cast<std::uint64_t>(i));
    }
    std::sort(sys.order_keys.begin(), sys.order_keys.end());
    const int rows = static_cast<int>(sys.order_keys.size());
    sys.left_end = sys.right_end = rows;
    if (coupling_radius > 0 && rows >= kSplitRows) {
      // a left column and a right one are more than width cells apart: farther than the radius
      const auto width = static_cast<std::uint64_t>(std::ceil(coupling_radius / cell));
      const std::uint64_t first = band_first(sys.order_keys, width);
      auto column_below = [](std::uint64_t c) {
        return [c](std::uint64_t key) { return (key >> 44) < c; };
      };
      const auto band =
          std::partition_point(sys.order_keys.begin(), sys.order_keys.end(), column_below(first));
      const auto right =
          std::partition_point(band, sys.order_keys.end(), column_below(first + width));
      if (band != sys.order_keys.begin() && right != sys.order_keys.end()) {
        sys.left_end = static_cast<int>(band - sys.order_keys.begin());
        sys.right_end = sys.left_end + static_cast<int>(sys.order_keys.end() - right);
        std::rotate(band, right, sys.order_keys.end());
      }
    }
    for (std::uint64_t key : sys.order_keys)
      sys.particle_of.push_back(static_cast<int>(key & 0xffffff));
  } else {
    for (int i = 0; i < count; ++i)
      if (unknown(i)) sys.particle_of.push_back(i);
    sys.left_end = sys.right_end = static_cast<int>(sys.particle_of.size());
  }
  sys.unknown_of.assign(count, -1);
  for (std::size_t r = 0; r < sys.particle_of.size(); ++r)
    sys.unknown_of[sys.particle_of[r]] = static_cast<int>(r);
}

}  // namespace

PpeSettings ppe_settings(const SceneDesc& sc, const KernelConstants& k,
                         const KernelConstants& k_lap, double dt) {
  PpeSettings set;
  set.density = sc.density;
  set.dt = dt;
  set.n0 = k.n0;
  set.n0_lap = k_lap.n0;
  set.lambda = k_lap.lambda;
  set.beta = sc.beta;
  set.source = sc.pressure_source;
  set.gamma = sc.pressure_relaxation_time ? std::min(1.0, dt / *sc.pressure_relaxation_time)
                                          : sc.pressure_gamma;
  set.relaxation = sc.pressure_relaxation;
  set.divergence_weight = sc.pressure_divergence_weight;
  set.surface_offset = sc.surface_offset * sc.l0;
  set.order_cell = sc.l0;
  set.coupling_radius = k_lap.re;
  return set;
}

void assemble_ppe(const NeighbourList& nl, const ParticleState& s, const Eigen::Matrix2Xd& v_star,
                  const PpeSettings& set, PpeSystem& sys, const Eigen::Matrix2Xd* body) {
  const int count = static_cast<int>(s.size());
  detect_free_surface(s.n, s.kind, set.beta * set.n0, sys.surface);
  if (set.surface_offset > 0 && body)
    surface_values(nl, s, *body, set.density, set.surface_offset, sys.surface, sys.p_surface);
  else
    sys.p_surface.setZero(count);
  order_unknowns(s, set.order_cell, set.coupling_radius, sys);
  const int rows = static_cast<int>(sys.particle_of.size());
  sys.b.resize(rows);
  // straight into compressed storage: a count of each row's entries, their offsets, then the
  // rows filled in parallel (each row on its own, so the thread count cannot change a value).
  // The matrix is symmetric, so the rows written as Eigen's columns give A itself.
  sys.row_start.assign(static_cast<std::size_t>(rows) + 1, 0);
  auto couples = [&](const Neighbour& nb) { return s.kind[nb.j] != Kind::Dummy && nb.w_lap != 0; };
  // the rows are visited in particle order, as the neighbour lists are stored
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    const int r = sys.unknown_of[i];
    if (r < 0) continue;
    int entries = 1;  // the diagonal
    for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb)
      if (couples(*nb) && sys.unknown_of[nb->j] >= 0) ++entries;
    sys.row_start[static_cast<std::size_t>(r) + 1] = entries;
  }
  for (int r = 0; r < rows; ++r) sys.row_start[r + 1] += sys.row_start[r];
  const int nonzeros = sys.row_start[rows];
  sys.A.resize(rows, rows);
  sys.A.resizeNonZeros(nonzeros);
  int* outer = sys.A.outerIndexPtr();
  int* inner = sys.A.innerIndexPtr();
  double* value = sys.A.valuePtr();
  std::copy(sys.row_start.begin(), sys.row_start.end(), outer);
  // each row in neighbour order first; the transpose below sorts the columns
  sys.scratch_col.resize(static_cast<std::size_t>(nonzeros));
  sys.scratch_value.resize(static_cast<std::size_t>(nonzeros));
  int* scratch_col = sys.scratch_col.data();
  double* scratch_value = sys.scratch_value.data();
  const double scale = set.lambda * set.n0_lap / (2.0 * kDim);
  const double rho = set.density, dt = set.dt;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    const int r = sys.unknown_of[i];
    if (r < 0) continue;
    double diag = 0, known = 0;
    int at = outer[r];
    for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
      if (!couples(*nb)) continue;
      diag += nb->w_lap;
      const int c = sys.unknown_of[nb->j];
      if (c >= 0) {
        scratch_col[at] = c;
        scratch_value[at] = -nb->w_lap;
        ++at;
      } else {
        known += nb->w_lap * sys.p_surface[nb->j];
      }
    }
    // a tiny compressibility keeps an isolated cluster (no surface neighbour) non-singular
    scratch_col[at] = r;
    scratch_value[at] = diag * (1.0 + 1e-9) + 1e-12;
    const double compression = (s.n[i] - set.n0) / set.n0;
    double rhs = -set.relaxation * rho / (dt * dt) * compression;
    if (set.source == PressureSource::Mixed)
      rhs = set.divergence_weight * rho / dt * divergence(nl, s.kind, v_star, i, set.n0) -
            set.gamma * rho / (dt * dt) * compression;
    sys.b[r] = -scale * rhs + known;
  }
  // Ascending columns, as Eigen's sparse storage requires: row r's entries go to their columns'
  // rows in the order of r. The pattern and the weights are symmetric (w_lap of r_ij = r_ji), so
  // the transpose is A itself.
  // Each thread fills the rows of its share in full (the same entries on any number of threads).
  sys.row_next.assign(sys.row_start.begin(), sys.row_start.end() - 1);
  bool symmetric = true;
#pragma omp parallel reduction(&& : symmetric)
  {
    const int share = omp_get_thread_num(), shares = omp_get_num_threads();
    const int first = static_cast<int>(static_cast<long>(rows) * share / shares);
    const int end = static_cast<int>(static_cast<long>(rows) * (share + 1) / shares);
    for (int r = 0; r < rows; ++r)
      for (int k = outer[r]; k < outer[r + 1]; ++k) {
        const int c = scratch_col[k];
        if (c < first || c >= end) continue;
        const int at = sys.row_next[c]++;
        if (at >= outer[c + 1]) {
          symmetric = false;
          continue;
        }
        inner[at] = r;
        value[at] = scratch_value[k];
      }
  }
  if (!symmetric) throw std::logic_error("PPE: the neighbour pattern is not symmetric");
}

void solve_ppe(PpeSystem& sys, PressureSolver& solver, Eigen::VectorXd& p) {
  const int rows = static_cast<int>(sys.particle_of.size());
  sys.x.resize(rows);
  for (int r = 0; r < rows; ++r) sys.x[r] = p[sys.particle_of[r]];  // warm start
  solver.set_unknowns(sys.particle_of);
  solver.set_blocks(sys.left_end, sys.right_end);
  if (rows > 0) solver.solve(sys.A, sys.b, sys.x);
  p = sys.p_surface;
  for (int r = 0; r < rows; ++r) p[sys.particle_of[r]] = std::max(0.0, sys.x[r]);
}

}  // namespace slosh
