// SPDX-License-Identifier: Apache-2.0
// `crease lookdev` at its interactive size: 3 lighting conditions × 3 variants of the sample's
// generic face (Catmull-Clark level 1, 131k triangles) at 960 × 540 with --preview, into a
// temporary folder (renders, contact sheet, differences and metrics against a reference
// variant, the report). Prints the whole run's time (goal ≤ 10 s on two cores), each phase's
// share (read from run_lookdev's progress steps), and the time a render spends building the
// geometry, which the run pays once rather than nine times. Best of three runs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <fmt/format.h>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "io/mesh_file.h"
#include "lookdev/lookdev.h"
#include "renderer/lookdev_file.h"
#include "renderer/render_scene.h"
#include "sample/face_model.h"

using namespace crease;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

void write_text(const fs::path& path, const std::string& text) {
  AtomicOutput out(path, {});
  std::FILE* f = std::fopen(out.temporary().c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  out.commit();
}

void write_exr(const fs::path& path, const Image& pixels) {
  ImageHeader header;
  header.display_window = header.data_window = pixels.bounds();
  header.channel_names = {"R", "G", "B", "A"};
  AtomicOutput out(path, {});
  write_image(out, pixels, header, {});
}

// The set-up: wrinkle-like detail in UV, a small sky map, three lighting conditions.
void write_setup(const fs::path& dir) {
  {
    AtomicOutput obj(dir / "face.obj", {});
    write_mesh_file(obj, sample::generic_face_mesh());
  }
  Image detail(Rect::from_size(512, 512), 4), sky(Rect::from_size(64, 32), 4);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) {
      detail.at(x, y, 1) = 0.15f * std::sin(float(y) * 0.4f);
      detail.at(x, y, 3) = 1;
    }
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const float up = 1.0f - float(y) / 32;
      for (int c = 0; c < 3; ++c) sky.at(x, y, c) = 0.1f + 0.6f * up * (c == 2 ? 1.2f : 1.0f);
      sky.at(x, y, 3) = 1;
    }
  write_exr(dir / "detail.exr", detail);
  write_exr(dir / "sky.exr", sky);
  write_text(dir / "scene.json", R"({
    "camera": {"eye": [190, 40, 560], "target": [0, -4, 20], "up": [0, 1, 0], "fov_deg": 30,
               "width": 960, "height": 540},
    "meshes": [{"obj": "face.obj", "subdiv": {"scheme": "catmark", "level": 1},
                "material": "skin"}],
    "materials": {"skin": {"type": "skin", "albedo": [0.56, 0.36, 0.28],
                           "mean_free_path": [1.2, 0.5, 0.25]}},
    "lights": [{"type": "environment", "color": [0.1, 0.1, 0.1]}],
    "samples": 16, "max_depth": 3})");
  write_text(dir / "look.json", R"({
    "scene": "scene.json",
    "variants": [{"name": "base"},
                 {"name": "wrinkles", "materials": {"skin": {"detail": {"file": "detail.exr"}}}},
                 {"name": "glossy", "materials": {"skin": {"roughness": 0.5, "specular": 1.5}}}],
    "lights": [
      {"name": "key_fill", "lights": [
        {"type": "directional", "name": "key", "direction": [-0.55, 0.5, 0.67],
         "irradiance": [2.6, 2.5, 2.4]},
        {"type": "sphere", "name": "fill", "center": [400, 0, 300], "radius": 40,
         "radiance": [0.4, 0.4, 0.45]}]},
      {"name": "rim", "lights": [
        {"type": "rect", "name": "rim", "center": [-300, 100, -200], "edge_u": [0, 0, 200],
         "edge_v": [0, 200, 0], "radiance": [8, 8, 8]},
        {"type": "environment", "name": "amb", "color": [0.08, 0.08, 0.09]}]},
      {"name": "sky", "lights": [{"type": "environment", "name": "sky", "map": "sky.exr"}]}],
    "reference": "base"})");
}

}  // namespace

int main() {
  const fs::path dir = fs::temp_directory_path() / fmt::format("crease-bench-lookdev-{}", getpid());
  fs::create_directories(dir);
  write_setup(dir);
  const renderer::LookdevFile file = renderer::read_lookdev_file(dir / "look.json");
  lookdev::LookdevOptions options;
  options.preview = true;
  options.command = "bench_lookdev";

  double best = 1e30;
  std::map<std::string, double> phases;  // of the best run
  for (int run = 0; run < 3; ++run) {
    std::map<std::string, double> times;
    Clock::time_point last = Clock::now();
    const Clock::time_point start = last;
    lookdev::run_lookdev(file, dir / "out", options, [&](const std::string& what) {
      const Clock::time_point now = Clock::now();
      const std::string phase = what.rfind("built", 0) == 0                     ? "geometry (once)"
                                : what.find("sample pass") != std::string::npos ? "renders"
                                : what.rfind("wrote renders", 0) == 0           ? "writing EXRs"
                                : what.rfind("wrote contact", 0) == 0           ? "contact sheet"
                                : what.rfind("wrote metrics", 0) == 0 ? "metrics and differences"
                                                                      : "report";
      times[phase] += seconds(now - last);
      last = now;
    });
    const double total = seconds(Clock::now() - start);
    if (total < best) best = total, phases = times;
  }
  std::printf("lookdev, 3 lights x 3 variants, 960x540, --preview: %.2f s (goal <= 10 s)\n", best);
  for (const auto& [phase, t] : phases) std::printf("  %-26s %6.2f s\n", phase.c_str(), t);

  // What building the geometry for each render would cost: 8 more builds.
  const Clock::time_point start = Clock::now();
  const renderer::SceneGeometry geometry(file.geometries.front().meshes);
  const double build = seconds(Clock::now() - start);
  std::printf("geometry build %.3f s (%zu triangles): built once, saving %.2f s of nine builds\n",
              build, geometry.triangle_count(), 8 * build);
  fs::remove_all(dir);
  return best <= 10 ? 0 : 1;
}
