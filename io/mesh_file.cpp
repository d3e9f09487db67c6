// SPDX-License-Identifier: Apache-2.0
#include "io/mesh_file.h"

#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include "io/input_file.h"
#include "io/number_text.h"
#include "io/obj_scan.h"
#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  return read_input_file(path, "OBJ file");
}

}  // namespace

Mesh read_mesh_file(const fs::path& path) {
  const std::string file = path.string();
  const std::string text = read_text(path);
  ObjScan scan = scan_obj(text, file);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, error;
  std::istringstream stream(text);
  // No material reader: mtllib lines are skipped. No triangulation: faces keep their corners.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &stream, nullptr, false))
    throw_bad_input(fmt::format("{}: {}", file, error));

  Mesh mesh;
  mesh.positions = std::move(scan.positions);
  mesh.uvs = std::move(scan.uvs);
  mesh.normals = std::move(scan.normals);
  for (const tinyobj::shape_t& shape : shapes) {
    std::size_t corner = 0;
    for (unsigned char size : shape.mesh.num_face_vertices) {
      mesh.face_sizes.push_back(size);
      for (unsigned k = 0; k < size; ++k, ++corner) {
        const tinyobj::index_t& index = shape.mesh.indices[corner];
        mesh.position_indices.push_back(index.vertex_index);
        if (scan.faces_have_uvs) mesh.uv_indices.push_back(index.texcoord_index);
        if (scan.faces_have_normals) mesh.normal_indices.push_back(index.normal_index);
      }
    }
  }
  // Both readers must agree face by face; a disagreement is a case the scan does not know.
  if (mesh.face_sizes != scan.face_sizes || attrib.vertices.size() != 3 * mesh.positions.size() ||
      attrib.texcoords.size() != 2 * mesh.uvs.size() ||
      attrib.normals.size() != 3 * mesh.normals.size())
    throw_processing(fmt::format(
        "{}: tinyobjloader read {} faces, {} vertices, where the check found {} faces, {} "
        "vertices",
        file, mesh.face_sizes.size(), attrib.vertices.size() / 3, scan.face_sizes.size(),
        mesh.positions.size()));
  if (std::string problem = mesh_problem(mesh); !problem.empty())
    throw_processing(fmt::format("{}: {}", file, problem));
  return mesh;
}

void write_mesh_file(AtomicOutput& out, const Mesh& mesh) {
  const std::string target = out.target().string();
  if (std::string problem = mesh_problem(mesh); !problem.empty())
    throw_processing(fmt::format("{}: {}", target, problem));
  std::string text = "# Crease " CREASE_VERSION "\n";
  for (const Eigen::Vector3d& p : mesh.positions)
    text += fmt::format("v {} {} {}\n", format_number(p.x()), format_number(p.y()),
                        format_number(p.z()));
  for (const Eigen::Vector2d& uv : mesh.uvs)
    text += fmt::format("vt {} {}\n", format_number(uv.x()), format_number(uv.y()));
  for (const Eigen::Vector3d& n : mesh.normals)
    text += fmt::format("vn {} {} {}\n", format_number(n.x()), format_number(n.y()),
                        format_number(n.z()));
  std::size_t corner = 0;
  for (int size : mesh.face_sizes) {
    text += 'f';
    for (int k = 0; k < size; ++k, ++corner) {
      text += fmt::format(" {}", mesh.position_indices[corner] + 1);
      if (mesh.has_uvs()) text += fmt::format("/{}", mesh.uv_indices[corner] + 1);
      if (mesh.has_normals())
        text += fmt::format("{}{}", mesh.has_uvs() ? "/" : "//", mesh.normal_indices[corner] + 1);
    }
    text += '\n';
  }
  out.commit_text(text);
}

}  // namespace crease
