// SPDX-License-Identifier: Apache-2.0
// `crease fit GENERIC.obj LANDMARKS.json MARKERS3D.csv -o FITTED.obj`: deforms the generic face
// so that its landmarks land on the 3D markers (similarity, then a 3D thin-plate spline).
#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/landmarks_file.h"
#include "io/marker_file.h"
#include "io/mesh_file.h"
#include "method/landmark_matching.h"
#include "nodes/error.h"
#include "nodes/mesh/face_fit.h"

namespace crease {
namespace {

struct FitCommandOptions {
  std::string generic, landmarks, markers, output;
  double lambda = 0;
};

void run_fit(const FitCommandOptions& o, const CommandContext& context) {
  AtomicOutput out(o.output, {o.generic, o.landmarks, o.markers});
  Progress progress("fit", 4, context.quiet);
  const Mesh generic = read_mesh_file(o.generic);
  progress.step(fmt::format("read {} ({} vertices, {} faces)", o.generic, generic.vertex_count(),
                            generic.face_count()));
  const std::vector<Landmark> landmarks =
      read_landmarks_file(o.landmarks, generic.vertex_count(), o.generic);
  const Markers markers = read_marker_file(o.markers);
  const MatchedLandmarks matching = match_landmarks(landmarks, markers, o.markers, o.landmarks);
  const std::vector<FitLandmark>& matched = matching.matched;
  const std::vector<std::string>& unmatched = matching.unmatched;
  progress.step(
      fmt::format("matched {} of {} landmarks to {}", matched.size(), landmarks.size(), o.markers));

  FaceFitOptions options;
  options.lambda = o.lambda;
  const FaceFit fit = fit_face(generic, matched, options, o.generic);
  progress.step(fmt::format("fit, lambda {:g}", o.lambda));
  write_mesh_file(out, fit.mesh);
  progress.step(fmt::format("wrote {}", o.output));

  // The outcome, quiet or not: what a user checks before going on.
  fmt::print(stderr,
             "fit: {} landmarks, max distance to their markers {:.3g} after the fit ({:.3g} RMS "
             "after the similarity, scale {:.6g}); flipped triangles: {} of {}\n",
             matched.size(), fit.max_landmark_error, fit.prealignment_rms, fit.prealignment.scale,
             fit.flipped_triangles, fit.triangles);
  if (!unmatched.empty())
    fmt::print(stderr, "fit: landmarks without a marker in {}, not used: {}\n", o.markers,
               fmt::join(unmatched, ", "));
}

}  // namespace

void add_fit_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<FitCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "fit",
      "Deform a generic face mesh so its landmark vertices land on 3D markers (similarity, then "
      "a 3D thin-plate spline); UVs and faces are kept");
  sub->add_option("generic", o->generic, "Generic face mesh (OBJ)")->required();
  sub->add_option("landmarks", o->landmarks,
                  "LANDMARKS.json: {\"marker_name\": vertex_index, ...}, indices from 0 in v-line "
                  "order")
      ->required();
  sub->add_option("markers", o->markers, "3D markers CSV (name,x,y,z), matched by name")
      ->required();
  sub->add_option("-o,--output", o->output, "Fitted mesh to write (OBJ)")->required();
  sub->add_option("--lambda", o->lambda,
                  "Regularisation in world units: 0 puts every landmark on its marker; more "
                  "bends less and misses the markers more")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->callback([o, &context] { run_fit(*o, context); });
}

}  // namespace crease
