// SPDX-License-Identifier: Apache-2.0
// `crease lookdev LOOKDEV.json -o DIR [--spp N] [--preview]`: a scene's material variants under a
// rig of lighting conditions, a labelled contact sheet and the differences from a reference
// variant, into one folder (lookdev/lookdev.h does the work).
#include "lookdev/lookdev.h"

#include <filesystem>

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "lookdev/graph.h"
#include "lookdev/paths.h"
#include "method/setting_text.h"
#include "nodes/error.h"
#include "renderer/lookdev_file.h"
#include "renderer/scene.h"

namespace crease {
namespace {

struct LookdevCommandOptions {
  std::string file, out, graph;
  bool report_only = false;
  lookdev::LookdevOptions run;
};

/// --graph without --report-only: the renders as a pipeline graph, nothing rendered.
void write_graph(const LookdevCommandOptions& o, const renderer::LookdevFile& file) {
  const int frames = lookdev::write_lookdev_graph(file, lookdev::LookdevGraphPaths(o.graph),
                                                  o.run.samples, o.run.preview);
  fmt::print(stderr,
             "lookdev: wrote {} and its {} frames' scenes. Render them with\n"
             "  crease run {} --frames 1-{}\n"
             "(or crease farm submit), then assemble {} with\n"
             "  crease lookdev {} -o {} --report-only --graph {}\n",
             o.graph, frames, command_line_text({o.graph}), frames, o.out,
             command_line_text({o.file}), command_line_text({o.out}), command_line_text({o.graph}));
}

void run_lookdev_command(LookdevCommandOptions o, const CommandContext& context) {
  const renderer::LookdevFile file = renderer::read_lookdev_file(o.file);
  o.run.command = context.command_line;
  if (o.report_only && o.graph.empty())
    throw_bad_input("lookdev: --report-only assembles the renders of a --graph; give it");
  if (!o.graph.empty() && !o.report_only) return write_graph(o, file);
  if (o.report_only) o.run.renders_from_graph = o.graph;
  Progress progress("lookdev", 1 + lookdev::lookdev_steps(file, o.run), context.quiet);
  progress.step(fmt::format("read {} ({} cameras, {} variants, {} lighting conditions)", o.file,
                            file.cameras.size(), file.variants.size(), file.rig.size()));
  const lookdev::LookdevSummary summary = lookdev::run_lookdev(
      file, o.out, o.run, [&](const std::string& what) { progress.step(what); });
  if (!file.reference && !file.reference_images)
    fmt::print(stderr, "lookdev: {} names no \"reference\", so there is no metrics.json\n", o.file);
  for (const std::string& note : summary.notes) fmt::print(stderr, "lookdev: {}\n", note);
  if (summary.failed > 0)
    throw_processing(fmt::format(
        "lookdev: {} of {} renders failed; {} shows which and why", summary.failed, summary.renders,
        (std::filesystem::path(o.out) / lookdev::paths::kReport).string()));
}

}  // namespace

void add_lookdev_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<LookdevCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "lookdev",
      "Render a scene's material variants under a rig of lighting conditions (LOOKDEV.json) into "
      "one folder: an EXR per pair, a labelled contact sheet and metrics against a reference");
  sub->add_option("lookdev", o->file, "LOOKDEV.json: the scene, its variants, the light rig")
      ->required();
  sub->add_option("-o,--output", o->out,
                  "Folder to write (new, empty, or a previous lookdev output, which is replaced)")
      ->required();
  sub->add_option("--spp", o->run.samples,
                  std::string(setting_text::kSamples) + " (default: the scene's \"samples\")")
      ->check(in_range(1, renderer::kMaxSamples));
  sub->add_flag("--preview", o->run.preview, setting_text::kPreview);
  sub->add_option("--graph", o->graph,
                  "Write the renders as a pipeline graph (GRAPH.json, one frame per camera, "
                  "lighting and variant, its scenes in GRAPH.frames/) for crease run or crease "
                  "farm submit, instead of rendering; with --report-only, the graph to read");
  sub->add_flag("--report-only", o->report_only,
                "Render nothing: assemble the folder from the renders of --graph's frames");
  sub->callback([o, &context] { run_lookdev_command(*o, context); });
}

}  // namespace crease
