// SPDX-License-Identifier: Apache-2.0
// `crease demo [--out DIR] [--quick]`: the whole method on the bundled sample capture, each step
// the subcommand a user would run, then its errors against the capture's truth.
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>

#include <fmt/format.h>

#include "cli/commands/demo_method.h"
#include "cli/commands/demo_report.h"
#include "cli/runtime/command.h"
#include "cli/runtime/progress.h"
#include "io/atomic_directory.h"
#include "io/atomic_output.h"
#include "io/colour.h"
#include "io/json_file.h"

namespace crease {
namespace {

namespace fs = std::filesystem;

struct DemoOptions {
  std::string out = "demo_out";
  bool quick = false;
};

// Works in `folder` for its lifetime, then goes back.
class WorkingFolder {
 public:
  explicit WorkingFolder(const fs::path& folder) : previous_(fs::current_path()) {
    fs::current_path(folder);
  }
  ~WorkingFolder() {
    std::error_code ec;
    fs::current_path(previous_, ec);
  }
  WorkingFolder(const WorkingFolder&) = delete;
  WorkingFolder& operator=(const WorkingFolder&) = delete;

 private:
  fs::path previous_;
};

// The last lines of the log, for a failed step (the log goes with the unfinished folder).
std::string log_tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  std::string text;
  for (const std::string& l : tail) text += "  | " + l + "\n";
  return text;
}

void run_demo(const DemoOptions& o, const CommandContext& context) {
  const auto start = std::chrono::steady_clock::now();
  AtomicDirectory folder(o.out, demo::paths::kSummary);
  ColourConfig::current();  // found before the working folder changes
  const demo::DemoSettings settings = demo::demo_settings(o.quick);
  nlohmann::ordered_json summary;
  {
    const WorkingFolder inside(folder.temporary());
    Progress progress("demo", demo::method_steps() + 1, context.quiet);
    try {
      demo::run_method(settings, [&](const std::string& what) { progress.step(what); });
    } catch (const std::exception&) {
      fmt::print(stderr, "demo: a step failed; the end of its log:\n{}",
                 log_tail(demo::paths::kLog, 15));
      throw;
    }
    summary = demo::measure_errors();
    progress.step("errors against the truth");
    summary["settings"] = {{"quick", o.quick},
                           {"photo_size", settings.photo_size},
                           {"uv_size", settings.uv_size},
                           {"relight_size", settings.relight_size},
                           {"relight_samples", settings.relight_samples}};
    summary["seconds"] =
        std::round(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() *
                   10) /
        10;
    AtomicOutput out(demo::paths::kSummary, {});
    write_json_text(out.temporary(), demo::paths::kSummary, summary);
    out.commit();
  }
  folder.commit();

  const fs::path& dir = folder.target();
  fmt::print(
      "crease demo: the method on Crease's sample capture, {:.0f} s; outputs in {}:\n"
      "  {:<28} rows: lights key_left, grazing_top, soft_right;\n"
      "  {:<28} columns: no detail, synthesized detail, ground truth\n"
      "  {:<28} the relit renders (EXR with N, PNG) and their SCENE.json files\n"
      "  {:<28} the lookdev report: the three columns under the three lights and a key light\n"
      "  {:<28} turned round the face in 12 steps, compared with the truth\n"
      "  {:<28} the sample capture (photos, cameras, lights, generic face, landmarks; truth/)\n"
      "  markers/ meshes/ normals/ detail/ expression_space/ held_out/: each step's outputs\n"
      "  {:<28} every step's command line (run from {}) and what it printed\n"
      "  {:<28} the errors below\n"
      "errors against the capture's truth:\n{}",
      summary["seconds"].get<double>(), dir.string(), "contact_sheet.png, .exr", "", "relight/",
      "lookdev/index.html", "", "capture/", "commands.txt, log.txt", dir.string(), "summary.json",
      demo::summary_text(summary));
}

}  // namespace

void add_demo_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* sub = app.add_subcommand(
      "demo",
      "The whole method on Crease's own sample capture: markers, triangulation, face fit, shape "
      "from shading, difference maps, bake, expression space, weights and blend for a held-out "
      "expression, relighting under three lights, a contact sheet, and the errors against the "
      "known truth");
  sub->add_option("--out", o->out,
                  "Folder to write (must not exist, be empty, or be an earlier demo's output, "
                  "which is replaced)")
      ->capture_default_str();
  sub->add_flag("--quick", o->quick,
                "Smaller UV maps and relit images, fewer samples (the same steps; for tests)");
  sub->callback([o, &context] { run_demo(*o, context); });
}

}  // namespace crease
