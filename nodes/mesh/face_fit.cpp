// SPDX-License-Identifier: Apache-2.0
#include "nodes/mesh/face_fit.h"

#include <cmath>

#include <Eigen/SVD>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "nodes/error.h"
#include "nodes/mesh/fan_triangles.h"
#include "nodes/mesh/thin_plate_spline.h"

namespace crease {
namespace {

void check_landmarks(const Mesh& mesh, const std::vector<FitLandmark>& landmarks,
                     const FaceFitOptions& options, const std::string& what) {
  auto fail = [&](const std::string& problem) {
    throw_bad_input(fmt::format("{}: {}", what, problem));
  };
  if (std::string problem = mesh_problem(mesh); !problem.empty()) fail(problem);
  if (!(options.lambda >= 0)) fail(fmt::format("lambda must be ≥ 0, got {}", options.lambda));
  if (landmarks.size() < 4)
    fail(fmt::format("{} landmark{} matched; the fit needs at least 4, not all on one plane",
                     landmarks.size(), landmarks.size() == 1 ? "" : "s"));
  double extent = 0;
  for (const FitLandmark& l : landmarks) {
    if (l.vertex < 0 || l.vertex >= mesh.vertex_count())
      fail(fmt::format("the landmark '{}' is vertex {}, outside the mesh's {} vertices", l.name,
                       l.vertex, mesh.vertex_count()));
    if (!l.target.allFinite()) fail(fmt::format("the marker '{}' is not finite", l.name));
    extent = std::max(extent, mesh.positions[std::size_t(l.vertex)].norm());
  }
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const Eigen::Vector3d& a = mesh.positions[std::size_t(landmarks[i].vertex)];
      const Eigen::Vector3d& b = mesh.positions[std::size_t(landmarks[j].vertex)];
      if (landmarks[i].vertex == landmarks[j].vertex || (a - b).norm() <= 1e-12 * extent)
        fail(fmt::format("the landmarks '{}' and '{}' are at the same place (vertices {} and {})",
                         landmarks[j].name, landmarks[i].name, landmarks[j].vertex,
                         landmarks[i].vertex));
    }
}

}  // namespace

FaceFit fit_face(const Mesh& mesh, const std::vector<FitLandmark>& landmarks,
                 const FaceFitOptions& options, const std::string& what) {
  check_landmarks(mesh, landmarks, options, what);
  const Eigen::Index n = Eigen::Index(landmarks.size());
  Eigen::MatrixXd from(n, 3), to(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    from.row(k) = mesh.positions[std::size_t(landmarks[std::size_t(k)].vertex)].transpose();
    to.row(k) = landmarks[std::size_t(k)].target.transpose();
  }
  // The affine part needs the landmarks to span 3D: the centred cloud's smallest singular value
  // must not vanish against the largest.
  const Eigen::VectorXd spread =
      Eigen::JacobiSVD<Eigen::MatrixXd>(from.rowwise() - from.colwise().mean()).singularValues();
  if (!(spread(2) > 1e-6 * spread(0)))
    throw_bad_input(fmt::format(
        "{}: the {} landmarks lie on one plane (or line); the fit needs some off that plane", what,
        n));

  FaceFit fit;
  fit.prealignment = fit_similarity(from, to, true, what);
  const Eigen::MatrixXd aligned = fit.prealignment.apply(from);
  fit.prealignment_rms = std::sqrt((to - aligned).rowwise().squaredNorm().mean());
  const ThinPlateSpline displacement(aligned, to - aligned, options.lambda);

  fit.mesh = mesh;
  fit.mesh.normals.clear();
  fit.mesh.normal_indices.clear();
  Mesh prealigned = fit.mesh;
  const Eigen::Matrix3d M = fit.prealignment.scale * fit.prealignment.rotation;
  const Eigen::Vector3d shift = fit.prealignment.translation;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.positions.size()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t v = range.begin(); v != range.end(); ++v) {
                        const Eigen::Vector3d x = M * mesh.positions[v] + shift;
                        prealigned.positions[v] = x;
                        fit.mesh.positions[v] = x + displacement(x).transpose();
                      }
                    });

  for (Eigen::Index k = 0; k < n; ++k)
    fit.max_landmark_error = std::max(
        fit.max_landmark_error,
        (fit.mesh.positions[std::size_t(landmarks[std::size_t(k)].vertex)] - to.row(k).transpose())
            .norm());
  for (const MeshTriangle& t : fan_triangles(mesh)) {
    ++fit.triangles;
    if (area_normal(prealigned, t).dot(area_normal(fit.mesh, t)) < 0) ++fit.flipped_triangles;
  }
  return fit;
}

}  // namespace crease
