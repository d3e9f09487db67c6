// SPDX-License-Identifier: Apache-2.0
#include "sample/sample_capture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "evaluation/parametric_mesh.h"
#include "io/atomic_output.h"
#include "io/camera_file.h"
#include "io/colour.h"
#include "io/data_image_file.h"
#include "io/image_file.h"
#include "io/json_file.h"
#include "io/landmarks_file.h"
#include "io/marker_file.h"
#include "io/mesh_file.h"
#include "io/number_text.h"
#include "io/weights_file.h"
#include "renderer/aov.h"
#include "renderer/integrator.h"
#include "renderer/render_scene.h"
#include "sample/capture_files.h"
#include "sample/capture_rig.h"
#include "sample/expressions.h"
#include "sample/face_model.h"
#include "sample/marker_paint.h"

namespace crease::sample {
namespace {

namespace fs = std::filesystem;

// The photos' albedo texture is finer than the photos, so a dot's edge stays sharp.
constexpr int kAlbedoSize = 2048;

// Shape from shading reads photos only where the face turns less than ~70° from the camera.
constexpr float kMaskFacing = 0.35f;

struct Writer {
  fs::path folder;
  std::string command;

  fs::path path(const std::string& name) const { return folder / name; }

  void image(const std::string& name, const ConstImageView& pixels,
             std::vector<std::string> channels, const std::string& colorspace, PixelType type) {
    AtomicOutput out(path(name), {});
    ImageHeader header;
    header.data_window = header.display_window = pixels.bounds();
    header.channel_names = std::move(channels);
    header.colorspace = colorspace;
    WriteOptions write;
    write.type = type;
    write.compression = type == PixelType::UInt8 ? "" : "zip";
    write.command = command;
    write_image(out, pixels, header, write);
  }

  // A vector map (normals, differences): float RGBA in the data space.
  void vectors(const std::string& name, const Image& map) {
    AtomicOutput out(path(name), {});
    ImageHeader like;
    like.data_window = like.display_window = map.bounds();
    write_vector_image(out, map, like, command);
  }

  void text(const std::string& name, const std::string& content) {
    AtomicOutput(path(name), {}).commit_text(content);
  }

  void json(const std::string& name, const nlohmann::ordered_json& value) {
    AtomicOutput out(path(name), {});
    write_json_text(out.temporary(), name, value);
    out.commit();
  }
};

// One camera's view of `geometry`: RGBA beauty (A = the share of samples that hit the face),
// then the world shading normal N when `normals`.
Image render_view(const std::shared_ptr<const renderer::SceneGeometry>& geometry,
                  const Camera& camera, const renderer::Material& material,
                  const std::vector<renderer::Light>& lights, int samples, bool normals) {
  renderer::Scene scene;
  scene.camera = camera;
  scene.materials = {material};
  scene.lights = lights;
  scene.samples = samples;
  scene.max_depth = 1;  // direct light: the photos follow the Lambertian model SFS inverts
  const renderer::RenderScene prepared(scene, geometry);
  const renderer::AovLayout layout(
      normals ? std::vector<std::string>{"N"} : std::vector<std::string>{}, lights);
  const Rect image = Rect::from_size(camera.width, camera.height);
  Image pixels(image, layout.channels());
  renderer::render(prepared, layout, {}, image, pixels);
  return pixels;
}

std::shared_ptr<const renderer::SceneGeometry> geometry_of(const Mesh& mesh,
                                                           const std::string& name) {
  // The photos see the polygons as they are (smoothly shaded): a marker's dot is then centred on
  // its vertex exactly, which is the truth the triangulation is measured against.
  renderer::SceneMesh face{name, mesh, {}, 0};
  return std::make_shared<const renderer::SceneGeometry>(std::vector<renderer::SceneMesh>{face});
}

renderer::Light directional(const Eigen::Vector3d& toward, double irradiance) {
  renderer::Light light;
  light.type = renderer::LightType::Directional;
  light.direction = toward.normalized().cast<float>();
  light.irradiance = renderer::Rgb::Constant(float(irradiance));
  return light;
}

// The front camera's true normals (camera space) from the render's N, valid where the face
// covers the whole pixel.
Image camera_normals(const Image& render, const Camera& camera) {
  Image normals(render.bounds(), 4);
  for (int y = render.bounds().y0; y < render.bounds().y1; ++y)
    for (int x = render.bounds().x0; x < render.bounds().x1; ++x) {
      const float* p = render.pixel(x, y);
      if (p[3] < 0.999f) continue;
      const Eigen::Vector3d n =
          camera.image_vector_from_world(Eigen::Vector3d(p[4], p[5], p[6])).normalized();
      float* q = normals.pixel(x, y);
      for (int c = 0; c < 3; ++c) q[c] = float(n[c]);
      q[3] = 1;
    }
  return normals;
}

// 1 where `keep` holds at every pixel within `radius` (a square), else 0.
Image eroded_mask(const Rect& bounds, int radius, const std::function<bool(int, int)>& keep) {
  Image mask(bounds, 1);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) {
      bool all = true;
      for (int dy = -radius; dy <= radius && all; ++dy)
        for (int dx = -radius; dx <= radius && all; ++dx)
          all = bounds.contains(x + dx, y + dy) && keep(x + dx, y + dy);
      mask.at(x, y, 0) = all ? 1.0f : 0.0f;
    }
  return mask;
}

Markers marker_positions(const Mesh& mesh, const std::vector<FaceMarker>& markers) {
  Markers m;
  m.positions.resize(Eigen::Index(markers.size()), 3);
  for (std::size_t i = 0; i < markers.size(); ++i) {
    m.names.push_back(markers[i].name);
    m.positions.row(Eigen::Index(i)) = mesh.positions[std::size_t(markers[i].vertex)].transpose();
  }
  return m;
}

// The layout an operator would click once in the neutral photo: the markers' pixels, to 0.1 px.
Markers layout_in(const Camera& camera, const Markers& neutral) {
  Markers layout;
  layout.names = neutral.names;
  layout.positions.resize(neutral.size(), 2);
  for (int i = 0; i < neutral.size(); ++i) {
    const Eigen::Vector2d p = camera.project(neutral.positions.row(i).transpose());
    layout.positions.row(i) = ((p * 10).array().round() / 10).matrix().transpose();
  }
  return layout;
}

// The front camera's photos of one expression, one per front light, and the true normals it sees;
// for the neutral, the front mask too.
void write_front_photos(Writer& w, const std::shared_ptr<const renderer::SceneGeometry>& geometry,
                        const CaptureRig& rig, const renderer::Material& material,
                        const SampleCaptureOptions& options, const SampleExpression& expression,
                        int& photos) {
  const ColourConfig& colour = ColourConfig::current();
  Image shot;
  for (std::size_t l = 0; l < rig.lights.size(); ++l) {
    const Image render =
        render_view(geometry, rig.front, material, {directional(rig.lights[l], rig.irradiance)},
                    options.samples, l == 0);
    w.image(files::photo(expression.name, l == 0 ? "front" : fmt::format("front_{}", l + 1)),
            photo_of(render, ++photos, options.camera), {"R", "G", "B"}, colour.working_space(),
            PixelType::Half);
    if (l == 0) shot = render;
  }
  const Image normals = camera_normals(shot, rig.front);
  w.vectors(files::truth_normals(expression.name), normals);
  if (expression.role != ExpressionRole::Neutral) return;
  // Where the face turns toward the camera and is lit by the first light: the nose's cast shadow
  // is not shading (the photo is darker there than its normal says), so it is left out as an
  // operator would paint it out.
  const Eigen::Vector3f s = rig.front.image_vector_from_world(rig.lights[0]).cast<float>();
  const float lit = float(MarkerPaint{}.skin[1] * rig.irradiance / std::numbers::pi);
  const Image mask = eroded_mask(normals.bounds(), 2, [&](int x, int y) {
    const Eigen::Vector3f n(normals.at(x, y, 0), normals.at(x, y, 1), normals.at(x, y, 2));
    return normals.at(x, y, 3) > 0 && n.z() > kMaskFacing &&
           shot.at(x, y, 1) > 0.5f * lit * std::max(0.0f, n.dot(s));
  });
  w.image(files::kFrontMask, mask, {"Y"}, colour.data_space(), PixelType::UInt8);
}

}  // namespace

int sample_capture_steps() {
  return 5 + 3 * int(sample_expressions().size());
}

void write_sample_capture(const fs::path& folder, const SampleCaptureOptions& options,
                          const std::string& command,
                          const std::function<void(const std::string&)>& step) {
  Writer w{folder, command};
  for (const char* sub : {"cameras", "calibration", "photos", "truth"})
    fs::create_directories(folder / sub);
  const ColourConfig& colour = ColourConfig::current();
  const std::vector<FaceMarker> markers = face_markers();
  const std::vector<SampleExpression> expressions = sample_expressions();
  std::vector<std::string> rigid;
  for (const FaceMarker& m : markers)
    if (m.rigid) rigid.push_back(m.name);

  // The generic face, its landmarks, and the subject the photos show.
  const Mesh generic = generic_face_mesh();
  {
    AtomicOutput out(w.path(files::kGeneric), {});
    write_mesh_file(out, generic);
    std::vector<Landmark> landmarks;
    for (const FaceMarker& m : markers) landmarks.push_back({m.name, m.vertex});
    AtomicOutput landmarks_out(w.path(files::kLandmarks), {});
    write_landmarks_file(landmarks_out, landmarks);
  }
  step(fmt::format("generic face ({} vertices, {} quads), {} landmarks", generic.vertex_count(),
                   generic.face_count(), markers.size()));

  // The rig: cameras, the calibrated light, the markers' layouts in the neutral photos.
  const CaptureRig rig = capture_rig(options.photo_size);
  for (const auto& [name, camera] :
       {std::pair{files::kFrontCamera, rig.front}, std::pair{files::kLeftCamera, rig.left},
        std::pair{files::kRightCamera, rig.right}}) {
    AtomicOutput out(w.path(name), {});
    write_camera_file(out, camera);
  }
  {
    AtomicOutput out(w.path(files::kStereoCameras), {});
    write_camera_pair_file(out, {rig.left, rig.right});
  }
  std::string light_lines;
  const std::string irradiance = format_number(rig.irradiance);
  for (const Eigen::Vector3d& world : rig.lights) {
    const Eigen::Vector3d s = rig.front.image_vector_from_world(world);
    light_lines += fmt::format("{} {} {} {} {} {}\n", format_number(s.x()), format_number(s.y()),
                               format_number(s.z()), irradiance, irradiance, irradiance);
  }
  w.text(files::kFrontLights,
         "# toward the front photos' lights, camera space (x right, y up, z toward the camera); "
         "irradiance\n# front, front_2, front_3\n" +
             light_lines);
  const Markers neutral_markers = marker_positions(expression_mesh(Latent::Zero()), markers);
  {
    AtomicOutput left(w.path(files::kLeftLayout), {});
    write_marker_file(left, layout_in(rig.left, neutral_markers));
    AtomicOutput right(w.path(files::kRightLayout), {});
    write_marker_file(right, layout_in(rig.right, neutral_markers));
  }
  step(fmt::format("cameras (front, left, right: {0}x{0}), lights, layouts", options.photo_size));

  const MarkerPaint paint;
  renderer::Material skin;
  skin.name = "skin";
  skin.albedo = renderer::Rgb(float(paint.skin[0]), float(paint.skin[1]), float(paint.skin[2]));
  const std::vector<renderer::Light> key_light{directional(rig.lights[0], rig.irradiance)};

  // The calibration sphere, photographed under the first front light where the face will be.
  {
    Mesh sphere = uv_sphere(rig.sphere_radius, 48, 96);
    for (Eigen::Vector3d& p : sphere.positions) p += rig.sphere_centre;
    const Image shot = render_view(geometry_of(sphere, "calibration sphere"), rig.front, skin,
                                   key_light, options.samples, false);
    w.image(files::kSphere, photo_of(shot, 0, options.camera), {"R", "G", "B"},
            colour.working_space(), PixelType::Half);
    const Image mask =
        eroded_mask(shot.bounds(), 0, [&](int x, int y) { return shot.at(x, y, 3) > 0.5f; });
    w.image(files::kSphereMask, mask, {"Y"}, colour.data_space(), PixelType::UInt8);
  }
  step("calibration sphere and its mask");

  renderer::Material painted = skin;
  painted.albedo = renderer::Rgb::Ones();
  painted.albedo_map.image =
      std::make_shared<const Image>(painted_albedo(markers, kAlbedoSize, paint));
  const auto side_lights = [&](const Camera& camera) {
    // Light from the camera and some from above: every dot is lit where the camera sees it.
    return std::vector<renderer::Light>{directional(camera.centre(), 2.6),
                                        directional({0, 0.8, 0.6}, 0.8)};
  };

  nlohmann::ordered_json manifest_expressions = nlohmann::ordered_json::array();
  int photos = 0;  // numbers each photo's noise
  for (const SampleExpression& e : expressions) {
    const Mesh mesh = expression_mesh(e.z);
    {
      AtomicOutput out(w.path(files::truth_mesh(e.name)), {});
      write_mesh_file(out, mesh);
      AtomicOutput markers_out(w.path(files::truth_markers(e.name)), {});
      write_marker_file(markers_out, marker_positions(mesh, markers));
    }
    w.vectors(files::truth_detail(e.name), detail_map(e.z, options.uv_size));
    step(fmt::format("{}: true mesh, markers and detail", e.name));

    const auto geometry = geometry_of(mesh, e.name);
    // The photos' detail map is twice as fine as the truth's, whose texels it then averages.
    renderer::Material front = skin, side = painted;
    front.detail.map.image = side.detail.map.image =
        std::make_shared<const Image>(detail_map(e.z, 2 * options.uv_size));
    if (e.role == ExpressionRole::HeldOut) {
      // The method synthesizes this one's detail from its markers: it needs no front photos.
      step(fmt::format("{}: no front photos (its detail is synthesized)", e.name));
    } else {
      write_front_photos(w, geometry, rig, front, options, e, photos);
      step(fmt::format("{}: front photos", e.name));
    }

    for (const auto& [view, camera] :
         {std::pair{"left", rig.left}, std::pair{"right", rig.right}}) {
      const Image side_shot =
          render_view(geometry, camera, side, side_lights(camera), options.samples, false);
      w.image(files::photo(e.name, view), photo_of(side_shot, ++photos, options.camera),
              {"R", "G", "B"}, colour.working_space(), PixelType::Half);
    }
    step(fmt::format("{}: left and right photos", e.name));

    nlohmann::ordered_json latent = nlohmann::ordered_json::object();
    for (int k = 0; k < kLatentCount; ++k) latent[latent_names()[std::size_t(k)]] = e.z[k];
    const char* role = e.role == ExpressionRole::Neutral   ? "neutral"
                       : e.role == ExpressionRole::HeldOut ? "held_out"
                                                           : "example";
    manifest_expressions.push_back({{"name", e.name}, {"role", role}, {"latent", latent}});
  }

  // The held-out expression's true weights: its latent parameters, since every example is one
  // latent at 1 and motion and detail are linear in them.
  {
    Weights truth;
    truth.names = {"neutral"};
    for (const std::string& n : latent_names()) truth.names.push_back(n);
    const Latent& z =
        std::find_if(expressions.begin(), expressions.end(), [](const SampleExpression& e) {
          return e.role == ExpressionRole::HeldOut;
        })->z;
    truth.global.values = {1 - z.sum()};
    for (int k = 0; k < kLatentCount; ++k) truth.global.values.push_back(z[k]);
    AtomicOutput out(w.path(files::kTruthWeights), {});
    write_weights_file(out, truth);
  }
  step("true weights of the held-out expression");

  nlohmann::ordered_json manifest;
  manifest["description"] =
      "Crease's sample capture: a procedural face, rendered by Crease (sample/ in the source)";
  manifest["units"] = "mm";
  manifest["photo_size"] = options.photo_size;
  manifest["uv_size"] = options.uv_size;
  manifest["samples"] = options.samples;
  manifest["camera_noise"] = {{"full_well", options.camera.full_well},
                              {"read_noise", options.camera.read_noise},
                              {"white", options.camera.white},
                              {"bits", options.camera.bits}};
  manifest["marker_color"] = {paint.dot[0], paint.dot[1], paint.dot[2]};
  manifest["marker_radius"] = paint.radius;
  manifest["rigid"] = rigid;
  manifest["expressions"] = manifest_expressions;
  w.json(files::kManifest, manifest);
  step(fmt::format("{} (rigid markers: {})", files::kManifest, fmt::join(rigid, ", ")));
}

}  // namespace crease::sample
