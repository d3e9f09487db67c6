// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "nodes/image/image_view.h"
#include "renderer/lookdev_file.h"

namespace crease::lookdev {

/// The files of a lookdev folder, relative to it.
namespace paths {
/// One render per (rig entry, variant): the scene's AOVs, as `crease render` writes them.
std::string render(const std::string& lighting, const std::string& variant);
inline constexpr const char* kSheet = "contact_sheet.exr";     ///< ACEScg, RGB
inline constexpr const char* kSheetPng = "contact_sheet.png";  ///< the default display view
inline constexpr const char* kMetrics = "metrics.json";        ///< only with a reference
}  // namespace paths

struct LookdevOptions {
  int samples = 0;       ///< per pixel; 0: the scene's "samples"
  bool preview = false;  ///< one direct-lighting pass (RenderOptions::preview)
  std::string command;   ///< the command line, stamped into every file and metrics.json
};

/// How one render differs from the reference variant's render under the same lighting.
struct LookdevDifference {
  /// relative_rmse() of the beauty's RGB, scene-linear ACEScg, over the pixels both cover.
  double relative_rmse = 0;
  /// psnr() (peak 1) and the mean LDR-ꟻLIP (flip(), flip_mean(), default viewing condition) of
  /// the beauty's RGB through the default display view (io/display_image.h), clamped to [0, 1].
  double psnr_db = 0, flip_mean = 0;
};

/// A reference beauty render (≥ 3 channels, RGB first) made ready to compare against: its
/// display-referred image is computed once, for every variant compared with it. The render must
/// outlive this.
class LookdevReference {
 public:
  explicit LookdevReference(const ConstImageView& beauty);
  /// The difference above between `test` and the reference. Throws Processing when they cover
  /// no common pixel.
  LookdevDifference compare(const ConstImageView& test) const;

 private:
  ConstImageView beauty_;
  Image display_;  ///< clamped display-referred RGB over the beauty's bounds
};

/// The number of steps run_lookdev() reports through `step`.
int lookdev_steps(const renderer::LookdevFile& file, const LookdevOptions& options);

/// Renders every (rig entry, variant) pair of `file` on geometry built once (the variants share
/// the scene's meshes and subdivision), each with RenderOptions{frame 0, options.samples,
/// options.preview} so that it equals `crease render` of the scene with that variant's materials
/// and that entry's lights; then writes into `dir`, all at once through an AtomicDirectory whose
/// stamp is contact_sheet.exr: each render (paths::render), the contact sheet (rows: rig entries,
/// columns: variants, labelled with their names) as paths::kSheet and paths::kSheetPng, with
/// a reference variant paths::kMetrics (docs/formats/lookdev.md), and the report index.html with
/// report/ (write_report(), lookdev/report.h). Every render is held in memory
/// until the sheet is made. `step` is called once per step (lookdev_steps()) with what was done.
/// Throws BadInput when `dir` cannot be written (AtomicDirectory's checks, made before any
/// rendering), and as the renderer and the writers do; nothing is left in `dir` then.
void run_lookdev(const renderer::LookdevFile& file, const std::filesystem::path& dir,
                 const LookdevOptions& options,
                 const std::function<void(const std::string&)>& step);

}  // namespace crease::lookdev
