// SPDX-License-Identifier: Apache-2.0
// `crease bake MESH.obj MAP.exr --camera CAM.json --size N -o MAP_UV.exr`: moves a camera-space
// vector map (a difference or normal map) into the mesh's UV layout and tangent space; with
// --inverse, a UV map back into the camera's image, for checking.
#include "nodes/mesh/bake.h"

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/camera_file.h"
#include "io/data_image_file.h"
#include "io/mesh_file.h"
#include "method/map_baking.h"
#include "nodes/error.h"
#include "nodes/image/image.h"
#include "nodes/mesh/uv_padding.h"

namespace crease {
namespace {

struct BakeCommandOptions {
  std::string mesh, map, camera, output, channels;
  int size = 0;
  int padding = 4;
  bool inverse = false;
  BakeOptions bake;
};

void run_bake(const BakeCommandOptions& o, const CommandContext& context) {
  if (!o.inverse && o.size < 1)
    throw_bad_input("bake: give the UV layout's size with --size N (N x N texels)");
  AtomicOutput out(o.output, {o.mesh, o.map, o.camera});
  require_exr_output(o.output, "vector maps");
  Progress progress("bake", o.inverse ? 6 : 7, context.quiet);

  const Mesh mesh = read_mesh_file(o.mesh);
  require_uv_layout(mesh, o.mesh);
  progress.step(fmt::format("read {} ({} vertices, {} faces)", o.mesh, mesh.vertex_count(),
                            mesh.face_count()));
  const Camera camera = read_camera_file(o.camera);
  progress.step(fmt::format("read {} ({}x{})", o.camera, camera.width, camera.height));
  ImageFile map = read_vector_image(o.map, o.channels);
  const Rect image = Rect::from_size(camera.width, camera.height);
  const Rect& display = map.header.display_window;
  if (!o.inverse && display != image)
    throw_bad_input(
        fmt::format("{}: the image is {} but {} describes a {}x{} image; the map must "
                    "be the camera's image",
                    o.map, window_text(display), o.camera, camera.width, camera.height));
  const int uv_size = o.inverse ? map.pixels.bounds().width() : o.size;
  if (o.inverse &&
      (map.pixels.bounds() != Rect::from_size(uv_size, uv_size) || display != map.pixels.bounds()))
    throw_bad_input(
        fmt::format("{}: a UV map is square with its data and display windows at "
                    "(0, 0); this one has data window {} and display window {}",
                    o.map, window_text(map.pixels.bounds()), window_text(display)));
  progress.step(fmt::format("read {}", o.map));

  MapBake bake;
  bake.step = [&](const std::string& what) { progress.step(what); };
  bake.options = o.bake;
  ImageHeader like = map.header;
  if (o.inverse) {
    const Image result = bake_uv_map(map.pixels, mesh, camera, o.mesh, bake);
    like.display_window = image;
    write_vector_image(out, result, like, context.command_line);
  } else {
    const Image padded =
        bake_camera_map(map.pixels, mesh, camera, o.mesh, uv_size, o.padding, bake);
    like.display_window = Rect::from_size(uv_size, uv_size);
    write_vector_image(out, padded, like, context.command_line);
  }
  progress.step(fmt::format("wrote {}", o.output));
}

}  // namespace

void add_bake_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<BakeCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "bake",
      "Move a camera-space vector map into the mesh's UV layout and tangent space (x = +u, "
      "y = +v, z = normal); --inverse maps a UV map back into the camera's image");
  sub->add_option("mesh", o->mesh, "Mesh with UVs (OBJ), in the camera's world units")->required();
  sub->add_option("map", o->map,
                  "Camera-space map (EXR, RGB = vector x right/y up/z toward the camera, A = "
                  "valid), the camera's image size; with --inverse, the UV map")
      ->required();
  sub->add_option("--camera", o->camera, "Camera JSON (K, R, t, width, height)")->required();
  sub->add_option("-o,--output", o->output, "Map to write (float EXR)")->required();
  CLI::Option* inverse =
      sub->add_flag("--inverse", o->inverse,
                    "Map a UV map (square EXR, tangent space) back into the camera's image");
  sub->add_option("--size", o->size, "UV layout size N: N x N texels")
      ->check(kPositive)
      ->excludes(inverse);
  sub->add_option("--padding", o->padding,
                  "Texels of padding around what was seen (RGB extrapolated, A = 0); 0 = none")
      ->check(in_range(0, kMaxUvPadding))
      ->capture_default_str()
      ->excludes(inverse);
  sub->add_option("--min-facing", o->bake.min_facing,
                  "Seen only where N.V exceeds this (N normal, V toward the camera)")
      ->check(in_range(-1.0, 1.0))
      ->capture_default_str();
  sub->add_option("--depth-tolerance", o->bake.depth_tolerance,
                  "Occlusion test tolerance, relative to the depth")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--channels", o->channels,
                  "Channels or layer holding the vectors, e.g. 'N' (default: R,G,B[,A])");
  sub->callback([o, &context] { run_bake(*o, context); });
}

}  // namespace crease
