#include "pressure_poisson.h"

#include "mps_operators.h"

namespace slosh {

void detect_free_surface(const Eigen::VectorXd& n, const std::vector<Kind>& kind, double threshold,
                         std::vector<char>& surface) {
  const auto count = kind.size();
  surface.assign(count, 0);
  for (std::size_t i = 0; i < count; ++i)
    surface[i] = kind[i] != Kind::Dummy && n[static_cast<Eigen::Index>(i)] < threshold;
}

void assemble_ppe(const NeighbourList& nl, const ParticleState& s, const Eigen::Matrix2Xd& v_star,
                  const PpeSettings& set, PpeSystem& sys) {
  const int count = static_cast<int>(s.size());
  detect_free_surface(s.n, s.kind, set.beta * set.n0, sys.surface);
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
    double diag = 0;
    for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
      if (s.kind[nb->j] == Kind::Dummy) continue;
      if (nb->w_lap == 0) continue;
      diag += nb->w_lap;
      const int c = sys.unknown_of[nb->j];
      if (c >= 0) sys.triplets.emplace_back(r, c, -nb->w_lap);
    }
    // a tiny compressibility keeps an isolated cluster (no surface neighbour) non-singular
    sys.triplets.emplace_back(r, r, diag * (1.0 + 1e-9) + 1e-12);
    const double compression = (s.n[i] - set.n0) / set.n0;
    double rhs = -set.relaxation * rho / (dt * dt) * compression;
    if (set.source == PressureSource::Mixed)
      rhs = rho / dt * divergence(nl, s.kind, v_star, i, set.n0) -
            set.gamma * rho / (dt * dt) * compression;
    sys.b[r] = -scale * rhs;
  }
  sys.A.resize(rows, rows);
  sys.A.setFromTriplets(sys.triplets.begin(), sys.triplets.end());
}

void solve_ppe(PpeSystem& sys, PressureSolver& solver, Eigen::VectorXd& p) {
  const int rows = static_cast<int>(sys.particle_of.size());
  sys.x.resize(rows);
  for (int r = 0; r < rows; ++r) sys.x[r] = p[sys.particle_of[r]];  // warm start
  if (rows > 0) solver.solve(sys.A, sys.b, sys.x);
  p.setZero();
  for (int r = 0; r < rows; ++r) p[sys.particle_of[r]] = std::max(0.0, sys.x[r]);
}

}  // namespace slosh
