// SPDX-License-Identifier: Apache-2.0
// `crease solve EXAMPLES.json MARKERS.csv -o WEIGHTS.json`: expression-space weights for marker
// frames (the convex QP of nodes/expression/simplex_qp.h after stabilization), one frame or a frame
// set.
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/frame_set.h"
#include "io/marker_file.h"
#include "method/expression_solve.h"
#include "method/setting_text.h"

namespace crease {
namespace {

struct SolveOptions {
  std::string examples, markers, output, frames;
  double lambda = 0;
  bool similarity = false;
};

// Σ_i |a_i − b_i| over the whole-face weights: one frame's share of the flicker.
double weight_change(const WeightVector& a, const WeightVector& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.values.size(); ++i) sum += std::abs(a.values[i] - b.values[i]);
  return sum;
}

void run_solve(const SolveOptions& o, const CommandContext& context) {
  const bool sequence = !o.frames.empty();
  if (sequence && (!has_frame_token(o.markers) || !has_frame_token(o.output)))
    throw_bad_input(fmt::format(
        "solve --frames {}: the markers ({}) and output ({}) paths need a frame token (####, @, "
        "%04d or $F4)",
        o.frames, o.markers, o.output));
  if (!sequence && (has_frame_token(o.markers) || has_frame_token(o.output)))
    throw_bad_input(fmt::format("solve: {} has a frame token; give the frames with --frames SET",
                                has_frame_token(o.markers) ? o.markers : o.output));
  if (!sequence && o.lambda != 0)
    throw_bad_input("solve: --lambda smooths weights across frames; it needs --frames SET");
  const std::vector<int> frames = sequence ? parse_frame_set(o.frames) : std::vector<int>{0};

  const ExampleSet set = read_examples_file(o.examples);
  std::vector<std::filesystem::path> inputs{o.examples, set.neutral_markers_file};
  for (const Example& e : set.examples) inputs.push_back(e.markers_file);
  const ExampleSolver solver(set, o.similarity);
  Progress progress("solve", std::int64_t(frames.size()), context.quiet);

  std::optional<ExampleSolver::Solved> previous;
  double flicker = 0, residual = 0;
  for (int frame : frames) {
    const std::string markers = sequence ? expand_frame_path(o.markers, frame) : o.markers;
    const std::string output = sequence ? expand_frame_path(o.output, frame) : o.output;
    std::vector<std::filesystem::path> frame_inputs = inputs;
    frame_inputs.emplace_back(markers);
    AtomicOutput out(output, frame_inputs);
    ExampleSolver::Solved solved =
        solver.solve(read_marker_file(markers), markers, o.lambda, previous ? &*previous : nullptr);
    write_weights_file(out, solved.weights);
    const double r = solved.weights.global.residual.value_or(0);
    residual += r;
    if (previous) flicker += weight_change(solved.weights.global, previous->weights.global);
    progress.step(fmt::format("{}residual {:.4g} -> {}",
                              sequence ? fmt::format("frame {} ", frame) : "", r, output));
    previous = std::move(solved);
  }
  if (sequence)
    fmt::print(stderr, "solve: {} frames, lambda {:g}: mean flicker {:.4g}, mean residual {:.4g}\n",
               frames.size(), o.lambda, frames.size() > 1 ? flicker / double(frames.size() - 1) : 0,
               residual / double(frames.size()));
}

}  // namespace

void add_solve_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* sub = app.add_subcommand(
      "solve",
      "Expression-space weights for markers: min |G - sum c_i G_i|^2, c >= 0, sum c = 1, after "
      "removing head motion on the rigid markers");
  sub->add_option("examples", o->examples, setting_text::kExamplesFile)->required();
  sub->add_option("markers", o->markers,
                  "Markers CSV of the frame to solve (name,x,y,z); with --frames, a path with a "
                  "frame token")
      ->required();
  sub->add_option("-o,--output", o->output,
                  "WEIGHTS.json to write; with --frames, a path with a frame token")
      ->required();
  sub->add_option("--frames", o->frames, "Frame set, e.g. 1001-1100, 1-100x2, 1,5,10-20");
  sub->add_option("--lambda", o->lambda,
                  "Temporal weight: adds lambda |c_t - c_{t-1}|^2, less flicker for more residual")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_flag("--similarity", o->similarity, setting_text::kSimilarity);
  sub->callback([o, &context] { run_solve(*o, context); });
}

}  // namespace crease
