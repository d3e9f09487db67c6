// SPDX-License-Identifier: Apache-2.0
#include "renderer/scene_json.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <fmt/format.h>

#include "io/camera_file.h"
#include "io/colour.h"
#include "io/frame_set.h"
#include "io/image_file.h"
#include "io/mesh_file.h"
#include "nodes/error.h"
#include "renderer/subdivision.h"
#include "renderer/subdivision_level.h"

namespace crease::renderer::scene_json {
namespace fs = std::filesystem;
namespace {

Rgb colour(const JsonValue& value) {
  const Eigen::Vector3d c = vector3(value);
  if (c.minCoeff() < 0) value.fail("colours cannot be negative");
  return c.cast<float>().array();
}

/// A reflectance: above 1 a surface would reflect more light than it receives, and paths
/// between such surfaces would gain energy at every bounce.
Rgb albedo(const JsonValue& value) {
  const Rgb a = colour(value);
  if (a.maxCoeff() > 1) value.fail("an albedo is a reflectance: each component in [0, 1]");
  return a;
}

/// The 4 × 4 affine mesh-to-world matrix, row-major; its linear part must be invertible.
Eigen::Matrix4d transform(const JsonValue& value) {
  const std::vector<JsonValue> rows = value.array();
  if (rows.size() != 4) value.fail("expected 4 rows of 4 numbers");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const std::vector<JsonValue> row = rows[std::size_t(r)].array();
    if (row.size() != 4) rows[std::size_t(r)].fail("expected 4 numbers");
    for (int c = 0; c < 4; ++c) m(r, c) = row[std::size_t(c)].number();
  }
  if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    value.fail("the last row must be [0, 0, 0, 1] (an affine transform)");
  if (!(std::abs(m.topLeftCorner<3, 3>().determinant()) > 0))
    value.fail("the transform is singular (it flattens the mesh)");
  return m;
}

void apply_transform(Mesh& mesh, const Eigen::Matrix4d& m) {
  const Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
  const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
  for (Eigen::Vector3d& p : mesh.positions) p = linear * p + m.topRightCorner<3, 1>();
  for (Eigen::Vector3d& n : mesh.normals) n = (normal_matrix * n).normalized();
  // A mirroring transform turns counter-clockwise corners clockwise: reverse every face's corners
  // so that the right-hand rule still gives the outward normal (nodes/mesh/mesh.h).
  if (linear.determinant() < 0) {
    const std::vector<int> offsets = face_offsets(mesh);
    for (int f = 0; f < mesh.face_count(); ++f) {
      auto reverse = [&](std::vector<int>& indices) {
        if (!indices.empty())
          std::reverse(indices.begin() + offsets[std::size_t(f)] + 1,
                       indices.begin() + offsets[std::size_t(f) + 1]);
      };
      reverse(mesh.position_indices);
      reverse(mesh.uv_indices);
      reverse(mesh.normal_indices);
    }
  }
}

Subdivision read_subdivision(const JsonValue& value) {
  value.require_object({"scheme", "level", "edge_px", "creases"});
  Subdivision s;
  const std::string scheme = value["scheme"].string();
  if (scheme == "catmark")
    s.scheme = SubdivScheme::Catmark;
  else if (scheme == "loop")
    s.scheme = SubdivScheme::Loop;
  else if (scheme == "none")
    s.scheme = SubdivScheme::None;
  else
    value["scheme"].fail(
        fmt::format("unknown scheme \"{}\"; expected catmark, loop or none", scheme));
  // Scheme none refines nothing, and ignores a level or edge_px given with it
  // (docs/formats/scene.md, "Subdivision").
  if (s.scheme != SubdivScheme::None) {
    if (value.has("level") == value.has("edge_px"))
      value.fail(
          "give the refinement as \"level\" (uniform levels) or \"edge_px\" (the longest "
          "refined edge in view, pixels), one of them");
    if (value.has("level"))
      s.level = whole_number(value["level"], 1, kMaxSubdivisionLevel);
    else
      s.edge_px = number_in(value["edge_px"], 1e-3, 1e6, "a length in pixels, 0.001 or more");
  }
  if (value.has("creases"))
    for (const JsonValue& c : value["creases"].array()) {
      c.require_object({"edge", "sharpness"});
      const std::vector<JsonValue> edge = c["edge"].array();
      if (edge.size() != 2) c["edge"].fail("expected two vertex indices");
      s.creases.push_back({whole_number(edge[0], 0, 1 << 30), whole_number(edge[1], 0, 1 << 30),
                           float(number_in(c["sharpness"], 0, 10, "a sharpness from 0 to 10"))});
    }
  return s;
}

TextureMap texture(const JsonValue& at, bool colour_map, const Reader& reader) {
  const fs::path path = reader.file(at);
  return at.reading([&] { return read_texture(path, colour_map); });
}

Material read_material(const std::string& name, const JsonValue& value, const Reader& reader) {
  value.require_object({"type", "albedo", "roughness", "specular", "mean_free_path", "maps"});
  Material m;
  m.name = name;
  const std::string type = value["type"].string();
  if (type == "lambert")
    m.type = MaterialType::Lambert;
  else if (type == "skin")
    m.type = MaterialType::Skin;
  else
    value["type"].fail(fmt::format("unknown material type \"{}\"; expected lambert or skin", type));
  if (m.type == MaterialType::Lambert)
    value.require_object({"type", "albedo", "maps"});  // the skin-only keys are errors here
  read_material_parameters(value, m);
  if (!value.has("maps")) return m;
  const JsonValue maps = value["maps"];
  if (m.type == MaterialType::Lambert)
    maps.require_object({"albedo", "normal", "detail"});
  else
    maps.require_object({"albedo", "specular", "roughness", "normal", "detail"});
  if (maps.has("albedo")) m.albedo_map = texture(maps["albedo"], true, reader);
  if (maps.has("specular")) m.specular_map = texture(maps["specular"], false, reader);
  if (maps.has("roughness")) m.roughness_map = texture(maps["roughness"], false, reader);
  if (maps.has("normal")) m.normal_map = texture(maps["normal"], false, reader);
  if (maps.has("detail")) read_detail(maps["detail"], m.detail, reader, true);
  return m;
}

}  // namespace

fs::path Reader::file(const JsonValue& value) const {
  std::string name = value.string("a file name (a string)");
  if (frame) name = expand_frame_path(name, *frame);
  fs::path p = name;
  p = p.is_absolute() ? p : folder / p;
  inputs->push_back(p);
  return p;
}

double number_in(const JsonValue& value, double lo, double hi, const char* what) {
  const double v = value.number();
  if (v < lo || v > hi) value.fail(fmt::format("expected {}, got {}", what, v));
  return v;
}

int whole_number(const JsonValue& value, int lo, int hi) {
  const double v = value.number();
  if (v != std::floor(v) || v < lo || v > hi)
    value.fail(fmt::format("expected a whole number from {} to {}, got {}", lo, hi, v));
  return int(v);
}

/// Three numbers, each within a float's range: the renderer works in float, where anything
/// beyond would become an infinity (and the image with it).
Eigen::Vector3d vector3(const JsonValue& value) {
  const std::vector<JsonValue> e = value.array();
  if (e.size() != 3) value.fail(fmt::format("expected 3 numbers, got {}", e.size()));
  const Eigen::Vector3d v(e[0].number(), e[1].number(), e[2].number());
  if (v.cwiseAbs().maxCoeff() > std::numeric_limits<float>::max())
    value.fail(fmt::format("{:g} is beyond a float's range", v.cwiseAbs().maxCoeff()));
  return v;
}

Eigen::Vector3d direction(const JsonValue& value) {
  const Eigen::Vector3d d = vector3(value);
  if (!(d.norm() > 0)) value.fail("a direction cannot have length 0");
  return d.normalized();
}

TextureMap read_texture(const fs::path& path, bool colour_map) {
  ImageFile file = read_image(path);
  const std::vector<std::string>& names = file.header.channel_names;
  auto find = [&](const char* name) {
    auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : int(it - names.begin());
  };
  int rgb[3] = {find("R"), find("G"), find("B")};
  if (rgb[0] < 0 || rgb[1] < 0 || rgb[2] < 0) rgb[0] = rgb[1] = rgb[2] = 0;
  const int a = find("A");
  const Image& src = file.pixels;
  auto image = std::make_shared<Image>(src.bounds(), 4);
  for (int y = src.bounds().y0; y < src.bounds().y1; ++y)
    for (int x = src.bounds().x0; x < src.bounds().x1; ++x) {
      float* out = image->pixel(x, y);
      for (int c = 0; c < 3; ++c) out[c] = src.at(x, y, rgb[c]);
      out[3] = a < 0 ? 1.0f : src.at(x, y, a);
    }
  if (colour_map) {
    const ColourConfig& config = ColourConfig::current();
    ColourTransformOptions options;
    options.from = input_colourspace(config, file.header, path.string());
    options.to = config.working_space();
    options.alpha_channel = 3;
    convert_colour(config, *image, *image, image->bounds(), options);
  }
  return {std::move(image)};
}

Camera read_scene_camera(const JsonValue& value, const Reader& reader) {
  if (value.has("capture")) {
    value.require_object({"capture"});
    const fs::path path = reader.file(value["capture"]);
    return value["capture"].reading([&] { return read_camera_file(path); });
  }
  value.require_object({"eye", "target", "up", "fov_deg", "width", "height"});
  const Eigen::Vector3d eye = vector3(value["eye"]), target = vector3(value["target"]);
  const Eigen::Vector3d up = direction(value["up"]);
  if (!((target - eye).norm() > 0)) value["target"].fail("the target is the eye");
  if ((target - eye).normalized().cross(up).norm() < 1e-6)
    value["up"].fail("up is along the view direction; it must say which way is up in the image");
  const double fov = number_in(value["fov_deg"], 1e-3, 179, "a field of view in (0, 180) degrees");
  const int width = whole_number(value["width"], 1, 65536);
  const int height = whole_number(value["height"], 1, 65536);
  return look_at(eye, target, up, fov, width, height);
}

void read_material_parameters(const JsonValue& value, Material& m) {
  if (value.has("albedo")) m.albedo = albedo(value["albedo"]);
  if (value.has("roughness"))
    m.roughness = float(number_in(value["roughness"], 0.01, 10, "a roughness scale in [0.01, 10]"));
  if (value.has("specular"))
    m.specular = float(number_in(value["specular"], 0, 10, "a specular scale in [0, 10]"));
  if (value.has("mean_free_path")) {
    const JsonValue mfp = value["mean_free_path"];
    m.mean_free_path = mfp.json().is_array()
                           ? colour(mfp)
                           : Rgb::Constant(float(number_in(mfp, 0, 1e30, "a length ≥ 0")));
    if ((m.mean_free_path > 0).any() && !(m.mean_free_path > 0).all())
      mfp.fail("a mean free path is positive in every channel, or 0 for no subsurface");
  }
}

void read_detail(const JsonValue& detail, DetailMap& d, const Reader& reader, bool file_required) {
  detail.require_object({"file", "strength", "mode"});
  if (file_required || detail.has("file"))
    d.map = texture(detail["file"], false, reader);
  else if (!d.map)
    detail.fail("the material has no detail map to change; give its \"file\"");
  if (detail.has("strength"))
    d.strength = float(number_in(detail["strength"], -100, 100, "a strength in ±100"));
  if (detail.has("mode")) {
    const std::string mode = detail["mode"].string();
    if (mode == "add")
      d.mode = DetailMode::Add;
    else if (mode == "rnm")
      d.mode = DetailMode::Rnm;
    else
      detail["mode"].fail(fmt::format("unknown mode \"{}\"; expected add or rnm", mode));
  }
}

Light read_light(const JsonValue& value, std::size_t index, const Reader& reader) {
  Light l;
  const std::string type = value["type"].string();
  l.name = value.has("name") ? value["name"].string() : fmt::format("light{}", index);
  if (type == "directional") {
    value.require_object({"type", "name", "direction", "irradiance"});
    l.type = LightType::Directional;
    l.direction = direction(value["direction"]).cast<float>();
    l.irradiance = colour(value["irradiance"]);
  } else if (type == "sphere") {
    value.require_object({"type", "name", "center", "radius", "radiance"});
    l.type = LightType::Sphere;
    l.centre = vector3(value["center"]).cast<float>();
    l.radius = float(number_in(value["radius"], 1e-30, 1e30, "a positive radius"));
    l.radiance = colour(value["radiance"]);
  } else if (type == "rect") {
    value.require_object({"type", "name", "center", "edge_u", "edge_v", "radiance"});
    l.type = LightType::Rect;
    l.centre = vector3(value["center"]).cast<float>();
    l.edge_u = vector3(value["edge_u"]).cast<float>();
    l.edge_v = vector3(value["edge_v"]).cast<float>();
    if (!(l.edge_u.cross(l.edge_v).norm() > 0))
      value["edge_v"].fail("the rectangle's edges are parallel: it has no area");
    l.radiance = colour(value["radiance"]);
  } else if (type == "environment") {
    value.require_object({"type", "name", "color", "map", "rotation_deg", "rotation_axis"});
    l.type = LightType::Environment;
    if (value.has("color")) l.radiance = colour(value["color"]);
    if (value.has("rotation_axis") && !value.has("rotation_deg"))
      value["rotation_axis"].fail("an axis without \"rotation_deg\" turns nothing");
    if (value.has("rotation_deg")) {
      const Eigen::Vector3d axis =
          value.has("rotation_axis") ? direction(value["rotation_axis"]) : Eigen::Vector3d::UnitY();
      const double degrees = number_in(value["rotation_deg"], -1e6, 1e6, "an angle in degrees");
      l.orientation = Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis)
                          .toRotationMatrix()
                          .cast<float>();
    }
    if (value.has("map")) {
      const fs::path path = reader.file(value["map"]);
      TextureMap map = value["map"].reading([&] { return read_texture(path, true); });
      const Rect b = map.image->bounds();
      if (b.width() != 2 * b.height())
        value["map"].fail(
            fmt::format("{}: a lat-long environment is twice as wide as it is high; "
                        "this one is {}x{}",
                        path.string(), b.width(), b.height()));
      // Light is drawn from the map's pixels as they are (a pixel of it seen directly, sampled
      // by its luminance): one infinity or NaN would spread NaNs over the image.
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x)
          for (int c = 0; c < 3; ++c)
            if (!std::isfinite(map.image->at(x, y, c)))
              value["map"].fail(
                  fmt::format("{}: pixel ({}, {}) is {} in channel {}; an "
                              "environment's pixels must be finite",
                              path.string(), x, y, map.image->at(x, y, c), "RGB"[c]));
      l.map = map.image;
    }
  } else {
    value["type"].fail(fmt::format(
        "unknown light type \"{}\"; expected directional, sphere, rect or environment", type));
  }
  return l;
}

std::string file_name_part(const JsonValue& value) {
  const std::string name = value.string("a name (a string)");
  const bool plain =
      name.size() <= 64 && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-' || c == '.';
      });
  if (!plain)
    value.fail(fmt::format(
        "\"{}\" cannot name output files: use 1 to 64 letters, digits, '_', '-' or '.', not "
        "starting with '.'",
        name));
  return name;
}

std::vector<Light> read_lights(const JsonValue& array, const Reader& reader) {
  const std::vector<JsonValue> lights = array.array();
  if (lights.empty()) array.fail("the scene holds no lights; it would render black");
  std::vector<Light> result;
  int environments = 0;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    result.push_back(read_light(lights[i], i, reader));
    for (std::size_t j = 0; j < i; ++j)
      if (result[j].name == result.back().name)
        lights[i].fail(
            fmt::format("lights[{}] has the same name, \"{}\"; each light's AOV needs "
                        "its own",
                        j, result[j].name));
    if (result.back().type == LightType::Environment && ++environments > 1)
      lights[i].fail("a scene has at most one environment");
  }
  return result;
}

std::vector<Material> read_materials(const JsonValue& value, const Reader& reader) {
  if (!value.json().is_object()) value.fail("expected an object of named materials");
  std::vector<Material> materials;
  for (const auto& [name, json] : value.json().items())
    materials.push_back(read_material(name, value[name], reader));
  return materials;
}

SceneMesh read_mesh(const JsonValue& value, const Reader& reader,
                    const std::vector<Material>& materials, const Camera& camera,
                    const MeshOverrides& overrides) {
  value.require_object({"obj", "material", "transform", "subdiv"});
  const JsonValue obj_value = overrides.obj ? *overrides.obj : value["obj"];
  const fs::path obj = (overrides.obj ? *overrides.reader : reader).file(obj_value);
  SceneMesh mesh;
  mesh.name = obj.string();
  mesh.mesh = obj_value.reading([&] { return read_mesh_file(obj); });
  const std::string material = value["material"].string("a material name (a string)");
  auto it = std::find_if(materials.begin(), materials.end(),
                         [&](const Material& m) { return m.name == material; });
  if (it == materials.end())
    value["material"].fail(fmt::format("no material is called \"{}\"", material));
  mesh.material = int(it - materials.begin());
  if (it->needs_uvs() && !mesh.mesh.has_uvs())
    obj_value.fail(
        fmt::format("{}: the mesh has no texture coordinates (vt), which material "
                    "\"{}\"'s maps need",
                    obj.string(), material));
  if (value.has("transform")) apply_transform(mesh.mesh, transform(value["transform"]));
  const std::optional<JsonValue> subdiv =
      overrides.subdiv ? overrides.subdiv
                       : (value.has("subdiv") ? std::optional(value["subdiv"]) : std::nullopt);
  if (subdiv) mesh.subdivision = read_subdivision(*subdiv);
  if (mesh.subdivision.edge_px > 0 && mesh_problem(mesh.mesh).empty())
    mesh.subdivision.level = level_for_edge_length(mesh.mesh, camera, mesh.subdivision.edge_px);
  if (std::string problem = subdivision_problem(mesh.mesh, mesh.subdivision); !problem.empty())
    (subdiv ? *subdiv : obj_value).fail(fmt::format("{}: {}", obj.string(), problem));
  return mesh;
}

}  // namespace crease::renderer::scene_json
