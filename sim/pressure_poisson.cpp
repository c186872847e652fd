#include "pressure_poisson.h"

#include "mps_operators.h"

#include <algorithm>
#include <cmath>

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

}  // namespace

PpeSettings ppe_settings(const SceneDesc& sc, const KernelConstants& k, const KernelConstants& k_lap,
                         double dt) {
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
  set.surface_offset = sc.surface_offset * sc.l0;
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
  sys.unknown_of.assign(count, -1);
  sys.particle_of.clear();
  for (int i = 0; i < count; ++i)
    if (s.kind[i] != Kind::Dummy && !sys.surface[i]) {
      sys.unknown_of[i] = static_cast<int>(sys.particle_of.size());
      sys.particle_of.push_back(i);
    }
  const int rows = static_cast<int>(sys.particle_of.size());
  sys.b.resize(rows);
  sys.triplets.clear();
  const double scale = set.lambda * set.n0_lap / (2.0 * kDim);
  const double rho = set.density, dt = set.dt;
  for (int r = 0; r < rows; ++r) {
    const int i = sys.particle_of[r];
    double diag = 0, known = 0;
    for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
      if (s.kind[nb->j] == Kind::Dummy) continue;
      if (nb->w_lap == 0) continue;
      diag += nb->w_lap;
      const int c = sys.unknown_of[nb->j];
      if (c >= 0)
        sys.triplets.emplace_back(r, c, -nb->w_lap);
      else
        known += nb->w_lap * sys.p_surface[nb->j];
    }
    // a tiny compressibility keeps an isolated cluster (no surface neighbour) non-singular
    sys.triplets.emplace_back(r, r, diag * (1.0 + 1e-9) + 1e-12);
    const double compression = (s.n[i] - set.n0) / set.n0;
    double rhs = -set.relaxation * rho / (dt * dt) * compression;
    if (set.source == PressureSource::Mixed)
      rhs = rho / dt * divergence(nl, s.kind, v_star, i, set.n0) -
            set.gamma * rho / (dt * dt) * compression;
    sys.b[r] = -scale * rhs + known;
  }
  sys.A.resize(rows, rows);
  sys.A.setFromTriplets(sys.triplets.begin(), sys.triplets.end());
}

void solve_ppe(PpeSystem& sys, PressureSolver& solver, Eigen::VectorXd& p) {
  const int rows = static_cast<int>(sys.particle_of.size());
  sys.x.resize(rows);
  for (int r = 0; r < rows; ++r) sys.x[r] = p[sys.particle_of[r]];  // warm start
  if (rows > 0) solver.solve(sys.A, sys.b, sys.x);
  p = sys.p_surface;
  for (int r = 0; r < rows; ++r) p[sys.particle_of[r]] = std::max(0.0, sys.x[r]);
}

}  // namespace slosh
