// SPDX-License-Identifier: Apache-2.0
#include "renderer/subdivision.h"

#include <cmath>
#include <set>
#include <utility>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include "nodes/error.h"

namespace crease::renderer {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
using Descriptor = Far::TopologyDescriptor;
using Factory = Far::TopologyRefinerFactory<Descriptor>;

/// A primvar as Far::PrimvarRefiner combines them: a fixed-size vector of doubles.
template <int N>
struct Primvar {
  double v[N] = {};
  void Clear(void* = nullptr) {
    for (double& x : v) x = 0;
  }
  void AddWithWeight(const Primvar& src, float weight) {
    for (int i = 0; i < N; ++i) v[i] += double(weight) * src.v[i];
  }
};

/// The triangles the renderer draws for `mesh` refined `subdivision.level` times: Catmark's
/// first level turns an n-gon into n quads, each further level a quad into four, and the quads
/// are drawn as two triangles; Loop's every level turns a triangle into four.
double refined_triangles(const Mesh& mesh, const Subdivision& subdivision) {
  const double growth = std::pow(4.0, subdivision.level - 1);
  if (subdivision.scheme == SubdivScheme::Loop) return 4 * growth * mesh.face_count();
  return 2 * growth * mesh.corner_count();
}

}  // namespace

std::string subdivision_problem(const Mesh& mesh, const Subdivision& subdivision) {
  if (std::string problem = mesh_problem(mesh); !problem.empty()) return problem;
  if (subdivision.scheme == SubdivScheme::Loop)
    for (int f = 0; f < mesh.face_count(); ++f)
      if (mesh.face_sizes[std::size_t(f)] != 3)
        return fmt::format("face {} has {} corners; Loop subdivision needs triangles", f,
                           mesh.face_sizes[std::size_t(f)]);
  if (subdivision.scheme != SubdivScheme::None &&
      refined_triangles(mesh, subdivision) > kMaxRefinedTriangles)
    return fmt::format(
        "level {}{} would make {:.3g} triangles of the mesh's {} faces, more than the renderer "
        "takes ({:.3g}, ~400 bytes each); {}",
        subdivision.level,
        subdivision.edge_px > 0 ? fmt::format(" (for edges of {} px)", subdivision.edge_px) : "",
        refined_triangles(mesh, subdivision), mesh.face_count(), kMaxRefinedTriangles,
        subdivision.edge_px > 0 ? "raise edge_px" : "lower the level");
  if (subdivision.scheme == SubdivScheme::None && !subdivision.creases.empty())
    return "creases need a subdivision scheme (catmark or loop)";
  if (subdivision.creases.empty()) return {};
  const std::set<std::pair<int, int>> edges = mesh_edges(mesh);
  for (const CreaseEdge& c : subdivision.creases)
    if (!edges.count({std::min(c.v0, c.v1), std::max(c.v0, c.v1)}))
      return fmt::format("the crease between vertices {} and {} is on no edge of the mesh", c.v0,
                         c.v1);
  return {};
}

Mesh subdivide(const Mesh& mesh, const Subdivision& subdivision, const std::string& what) {
  if (std::string problem = subdivision_problem(mesh, subdivision); !problem.empty())
    throw_bad_input(fmt::format("{}: {}", what, problem));
  if (subdivision.scheme == SubdivScheme::None) return mesh;

  Descriptor desc;
  desc.numVertices = mesh.vertex_count();
  desc.numFaces = mesh.face_count();
  desc.numVertsPerFace = mesh.face_sizes.data();
  desc.vertIndicesPerFace = mesh.position_indices.data();
  std::vector<int> crease_pairs;
  std::vector<float> crease_weights;
  for (const CreaseEdge& c : subdivision.creases) {
    crease_pairs.insert(crease_pairs.end(), {c.v0, c.v1});
    crease_weights.push_back(c.sharpness);
  }
  desc.numCreases = int(crease_weights.size());
  desc.creaseVertexIndexPairs = crease_pairs.data();
  desc.creaseWeights = crease_weights.data();
  Descriptor::FVarChannel uv_channel;
  if (mesh.has_uvs()) {
    uv_channel.numValues = int(mesh.uvs.size());
    uv_channel.valueIndices = mesh.uv_indices.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &uv_channel;
  }

  Sdc::Options options;
  options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  options.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_CORNERS_ONLY);
  const Sdc::SchemeType scheme =
      subdivision.scheme == SubdivScheme::Loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(scheme, options)));
  if (!refiner) throw_bad_input(fmt::format("{}: OpenSubdiv cannot build its topology", what));
  Far::TopologyRefiner::UniformOptions uniform(subdivision.level);
  uniform.fullTopologyInLastLevel = true;  // Limit() needs the last level's full topology
  refiner->RefineUniform(uniform);

  // Refine level by level in two ping-pong buffers, then take the last level to the limit.
  const Far::PrimvarRefiner primvars(*refiner);
  std::vector<Primvar<3>> positions(mesh.positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    for (int k = 0; k < 3; ++k) positions[i].v[k] = mesh.positions[i][k];
  std::vector<Primvar<2>> uvs(mesh.uvs.size());
  for (std::size_t i = 0; i < uvs.size(); ++i)
    for (int k = 0; k < 2; ++k) uvs[i].v[k] = mesh.uvs[i][k];
  for (int level = 1; level <= subdivision.level; ++level) {
    const Far::TopologyLevel& next = refiner->GetLevel(level);
    std::vector<Primvar<3>> refined(std::size_t(next.GetNumVertices()));
    Primvar<3>* to = refined.data();
    primvars.Interpolate(level, positions.data(), to);
    positions = std::move(refined);
    if (mesh.has_uvs()) {
      std::vector<Primvar<2>> refined_uvs(std::size_t(next.GetNumFVarValues(0)));
      Primvar<2>* uvs_to = refined_uvs.data();
      primvars.InterpolateFaceVarying(level, uvs.data(), uvs_to, 0);
      uvs = std::move(refined_uvs);
    }
  }
  std::vector<Primvar<3>> limit(positions.size()), du(positions.size()), dv(positions.size());
  Primvar<3>*limit_to = limit.data(), *du_to = du.data(), *dv_to = dv.data();
  primvars.Limit(positions.data(), limit_to, du_to, dv_to);
  std::vector<Primvar<2>> limit_uvs(uvs.size());
  Primvar<2>* limit_uvs_to = limit_uvs.data();
  if (mesh.has_uvs()) primvars.LimitFaceVarying(uvs.data(), limit_uvs_to, 0);

  const Far::TopologyLevel& last = refiner->GetLevel(subdivision.level);
  Mesh out;
  for (const Primvar<3>& p : limit) out.positions.emplace_back(p.v[0], p.v[1], p.v[2]);
  for (const Primvar<2>& t : limit_uvs) out.uvs.emplace_back(t.v[0], t.v[1]);
  std::vector<Eigen::Vector3d> orientation(limit.size(), Eigen::Vector3d::Zero());
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    const Far::ConstIndexArray corners = last.GetFaceVertices(f);
    out.face_sizes.push_back(corners.size());
    Eigen::Vector3d area = Eigen::Vector3d::Zero();  // Newell's polygon normal
    for (int c = 0; c < corners.size(); ++c) {
      const Eigen::Vector3d& a = out.positions[std::size_t(corners[c])];
      const Eigen::Vector3d& b = out.positions[std::size_t(corners[(c + 1) % corners.size()])];
      area += a.cross(b);
    }
    for (int c = 0; c < corners.size(); ++c) {
      out.position_indices.push_back(corners[c]);
      orientation[std::size_t(corners[c])] += area;
    }
    if (mesh.has_uvs())
      for (int value : last.GetFaceFVarValues(f, 0)) out.uv_indices.push_back(value);
  }
  for (std::size_t i = 0; i < limit.size(); ++i) {
    const Eigen::Vector3d a(du[i].v[0], du[i].v[1], du[i].v[2]);
    const Eigen::Vector3d b(dv[i].v[0], dv[i].v[1], dv[i].v[2]);
    Eigen::Vector3d n = a.cross(b);
    // Where the limit tangents are degenerate (they can vanish at extraordinary boundary
    // corners) the faces' own orientation is the normal.
    if (!(n.norm() > 1e-12 * (a.norm() * b.norm()) && n.norm() > 0)) n = orientation[i];
    if (n.dot(orientation[i]) < 0) n = -n;
    out.normals.push_back(n.norm() > 0 ? n.normalized() : Eigen::Vector3d::Zero());
  }
  out.normal_indices = out.position_indices;
  return out;
}

}  // namespace crease::renderer
