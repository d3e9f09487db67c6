// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/silhouette_normals.h"

#include <cmath>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace crease {

Image silhouette_normals(const ConstImageView& mask, const Rect& domain) {
  require_covers(mask, domain, "silhouette_normals", "mask");
  Image normals(domain, 4);
  if (domain.empty()) return normals;

  // Unknowns: the mask's pixels in row order; -1 outside.
  const auto at = [&](int x, int y) {
    return std::size_t(y - domain.y0) * std::size_t(domain.width()) + std::size_t(x - domain.x0);
  };
  std::vector<int> index(std::size_t(domain.area()), -1);
  int unknowns = 0;
  for (int y = domain.y0; y < domain.y1; ++y)
    for (int x = domain.x0; x < domain.x1; ++x)
      if (mask.pixel(x, y)[0] > 0.5f) index[at(x, y)] = unknowns++;
  if (unknowns == 0) return normals;
  const auto unknown = [&](int x, int y) { return domain.contains(x, y) ? index[at(x, y)] : -1; };

  // The 5-point Laplacian, −Δh = 1, with h = 0 at the outside neighbours (Dirichlet).
  constexpr int kSteps[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(unknowns) * 5);
  for (int y = domain.y0; y < domain.y1; ++y)
    for (int x = domain.x0; x < domain.x1; ++x) {
      const int i = unknown(x, y);
      if (i < 0) continue;
      entries.emplace_back(i, i, 4.0);
      for (const auto& d : kSteps)
        if (int j = unknown(x + d[0], y + d[1]); j >= 0) entries.emplace_back(i, j, -1.0);
    }
  Eigen::SparseMatrix<double> laplacian(unknowns, unknowns);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(laplacian);
  if (solver.info() != Eigen::Success)
    throw_processing("silhouette_normals: the Poisson system could not be factorised");
  const Eigen::VectorXd h = solver.solve(Eigen::VectorXd::Ones(unknowns));

  const auto height = [&](int x, int y) {
    const int i = unknown(x, y);
    return i < 0 ? 0.0 : h[i];
  };
  // z = 2√h has ∇z = ∇h/√h, so the normal (−∂z/∂x, −∂z/∂y_up, 1) is proportional to
  // (−∂h/∂x, ∂h/∂row, √h): rows run down, the camera's y up.
  for (int y = domain.y0; y < domain.y1; ++y)
    for (int x = domain.x0; x < domain.x1; ++x) {
      const int i = unknown(x, y);
      if (i < 0) continue;
      const Eigen::Vector3d n(-(height(x + 1, y) - height(x - 1, y)) / 2,
                              (height(x, y + 1) - height(x, y - 1)) / 2, std::sqrt(h[i]));
      const Eigen::Vector3d unit = n.normalized();
      float* out = normals.pixel(x, y);
      out[0] = float(unit.x());
      out[1] = float(unit.y());
      out[2] = float(unit.z());
      out[3] = 1.0f;
    }
  return normals;
}

}  // namespace crease
