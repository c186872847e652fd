#include "sim/fluid/mps_operators.h"

#include <algorithm>

namespace slosh {

void number_density(const NeighbourList& nl, Eigen::VectorXd& n) {
  const int count = static_cast<int>(n.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < count; ++i) {
    double sum = 0;
    for (auto nb = nl.inner_begin(i), end = nl.inner_end(i); nb != end; ++nb) sum += nb->w;
    n[i] = sum;
  }
}

Eigen::Vector2d laplacian(const NeighbourList& nl, const std::vector<Kind>& kind,
                          const Eigen::Matrix2Xd& v, int i, double lambda, double n0,
                          bool skip_walls) {
  Eigen::Vector2d sum(0, 0);
  for (const Neighbour* nb = nl.begin(i); nb != nl.end(i); ++nb) {
    if (kind[nb->j] == Kind::Dummy || (skip_walls && kind[nb->j] == Kind::Wall)) continue;
    sum += (v.col(nb->j) - v.col(i)) * nb->w_lap;
  }
  return (2.0 * kDim / (lambda * n0)) * sum;
}

double divergence(const NeighbourList& nl, const std::vector<Kind>& kind, const Eigen::Matrix2Xd& v,
                  int i, double n0) {
  double sum = 0;
  for (auto nb = nl.inner_begin(i), end = nl.inner_end(i); nb != end; ++nb) {
    if (kind[nb->j] == Kind::Dummy) continue;
    const Eigen::Vector2d dv = v.col(nb->j) - v.col(i);
    sum += (dv.x() * nb->dx + dv.y() * nb->dy) / nb->r2 * nb->w;
  }
  return kDim / n0 * sum;
}

Eigen::Vector2d pressure_gradient(const NeighbourList& nl, const std::vector<Kind>& kind,
                                  const Eigen::VectorXd& p, int i, double n0, bool corrected) {
  double p_min = p[i];
  for (auto nb = nl.inner_begin(i), end = nl.inner_end(i); nb != end; ++nb)
    if (kind[nb->j] != Kind::Dummy) p_min = std::min(p_min, p[nb->j]);
  Eigen::Vector2d sum(0, 0);
  double cxx = 0, cxy = 0, cyy = 0;  // corrective matrix C = sum w r r^T / r^2
  for (auto nb = nl.inner_begin(i), end = nl.inner_end(i); nb != end; ++nb) {
    if (kind[nb->j] == Kind::Dummy) continue;
    const double s = (p[nb->j] - p_min) / nb->r2 * nb->w;
    sum.x() += s * nb->dx;
    sum.y() += s * nb->dy;
    const double c = nb->w / nb->r2;
    cxx += c * nb->dx * nb->dx;
    cxy += c * nb->dx * nb->dy;
    cyy += c * nb->dy * nb->dy;
  }
  // on a full lattice C = (n0/d) I, the standard form; fall back to it when C is near singular
  const double det = cxx * cyy - cxy * cxy;
  const double full = n0 / kDim;
  if (!corrected || !(det > kCorrectionMinDet * full * full)) return kDim / n0 * sum;
  return Eigen::Vector2d(cyy * sum.x() - cxy * sum.y(), cxx * sum.y() - cxy * sum.x()) / det;
}

}  // namespace slosh
