// SPDX-License-Identifier: Apache-2.0
// `crease run GRAPH.json --frames SET [--resume | --force] [--threads N]`: a pipeline graph's steps
// in dependency order, frame after frame, each step the subcommand it names
// (cli/runtime/step_command.h).
#include <algorithm>
#include <cstdio>
#include <optional>
#include <set>
#include <string>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "cli/runtime/step_command.h"
#include "io/frame_set.h"
#include "io/pipeline_graph.h"
#include "nodes/error.h"
#include "pipeline/frame_chunks.h"
#include "pipeline/frame_plan.h"

namespace crease {
namespace {

struct RunOptions {
  std::string graph, frames;
  bool resume = false, force = false;
  int chunk = 0;
  long task = -1;
  int first = 0, last = 0;
  bool has_first = false, has_last = false;
  int threads = 0;
};

bool graph_has_frame_tokens(const PipelineGraph& graph) {
  for (const PipelineStep& step : graph.steps)
    for (const auto* list : {&step.inputs, &step.outputs})
      for (const StepArgument& argument : *list)
        for (const std::string& pattern : argument.values)
          if (has_frame_token(pattern)) return true;
  return false;
}

/// The frames this run is asked for: the set, or one farm task's part of it.
std::vector<int> requested_frames(const RunOptions& o, const PipelineGraph& graph) {
  if (o.frames.empty()) {
    if (graph_has_frame_tokens(graph))
      throw_bad_input(
          fmt::format("{}: its paths hold frame tokens: give the frames with "
                      "--frames (e.g. 1001-1100)",
                      graph.file.string()));
    if (o.chunk > 0 || o.task >= 0 || o.has_first || o.has_last)
      throw_bad_input("--chunk, --task, --first and --last choose among the frames of --frames");
    return {0};  // a graph without tokens runs once; no path depends on the number
  }
  std::vector<int> frames = parse_frame_set(o.frames);
  const bool by_index = o.chunk > 0 || o.task >= 0;
  const bool by_range = o.has_first || o.has_last;
  if (by_index && by_range)
    throw_bad_input("--chunk/--task and --first/--last both choose frames; give one pair");
  if (by_index) {
    if (o.chunk <= 0 || o.task < 0)
      throw_bad_input("--chunk N and --task I go together: task I of the set in chunks of N");
    return chunk_frames(frames, o.chunk, o.task);
  }
  if (by_range) {
    if (!o.has_first || !o.has_last) throw_bad_input("--first and --last go together");
    return frames_between(frames, o.first, o.last);
  }
  return frames;
}

enum class Outcome { Done, Skipped, Failed, Blocked };

struct Failure {
  ErrorKind kind;
  std::string message;
};

/// Runs one step; on failure, what kind it was and why.
std::optional<Failure> try_step(const StepCommands& commands, const PlannedStep& planned) {
  try {
    commands.run(planned.step, planned.files);
    return std::nullopt;
  } catch (const Error& e) {
    return Failure{e.kind(), e.what()};
  } catch (const std::bad_alloc&) {
    return Failure{ErrorKind::Transient, "out of memory"};
  } catch (const std::exception& e) {  // a library's own error: the computation failed
    return Failure{ErrorKind::Processing, e.what()};
  }
}

/// The exit status a set of failures deserves: the most retryable kind among them, so a farm
/// retries a task whose failures include a transient one (the retry skips finished frames).
ErrorKind worst(const std::vector<ErrorKind>& kinds) {
  auto has = [&](ErrorKind k) { return std::find(kinds.begin(), kinds.end(), k) != kinds.end(); };
  if (has(ErrorKind::Transient)) return ErrorKind::Transient;
  if (has(ErrorKind::Processing) || kinds.empty()) return ErrorKind::Processing;
  return ErrorKind::BadInput;
}

void run_graph(const RunOptions& o, const CommandContext& context) {
  if (o.resume && o.force)
    throw_bad_input("--resume skips what exists and --force remakes it; give one of them");
  std::optional<tbb::global_control> thread_limit;
  if (o.threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);

  // Everything that can be wrong with the job is found before any step runs.
  const PipelineGraph graph = read_pipeline_graph(o.graph);
  const StepCommands commands(graph);
  const std::vector<int> frames = requested_frames(o, graph);
  const bool numbered = !o.frames.empty();
  const std::vector<FramePlan> plans = plan_frames(graph, frames, o.force);
  for (const PlannedStep& planned : plans.front().steps)
    commands.check(planned.step, planned.files);

  auto frame_name = [&](int frame) {
    return numbered ? fmt::format("frame {}", frame) : std::string("graph");
  };
  const bool progress_lines = !context.quiet && ::isatty(STDERR_FILENO) != 1;
  const auto progress_total = std::int64_t(plans.size() * graph.steps.size());
  Progress progress("run", progress_total, context.quiet);
  std::size_t units = 0, ran = 0, skipped = 0;
  std::vector<ErrorKind> failures;
  std::set<int> failed_frames;  // with a step that failed or could not run
  for (const FramePlan& plan : plans) {
    std::vector<Outcome> outcomes;
    for (const PlannedStep& planned : plan.steps) {
      const PipelineStep& step = graph.steps[planned.step];
      std::string what;
      Outcome outcome = Outcome::Done;
      // A step reading from one that failed, or was not run, is not run either.
      auto blocker = std::find_if(planned.after.begin(), planned.after.end(), [&](std::size_t p) {
        return outcomes[p] == Outcome::Failed || outcomes[p] == Outcome::Blocked;
      });
      if (!planned.run) {
        outcome = Outcome::Skipped;
        what = "skipped: its outputs exist";
        ++skipped;
      } else if (blocker != planned.after.end()) {
        outcome = Outcome::Blocked;
        what = fmt::format("not run: {} failed", graph.steps[plan.steps[*blocker].step].name);
        failed_frames.insert(plan.frame);
      } else if (auto failure = try_step(commands, planned)) {
        outcome = Outcome::Failed;
        failures.push_back(failure->kind);
        failed_frames.insert(plan.frame);
        what = "FAILED";
        fmt::print(stderr, "crease run: {}, step {}: {}\n", frame_name(plan.frame), step.label(),
                   failure->message);
      } else {
        what = "done";
        ++ran;
      }
      outcomes.push_back(outcome);
      progress.step(fmt::format("{} {} {}", frame_name(plan.frame), step.label(), what));
      ++units;
      if (context.progress) context.progress(std::int64_t(units), progress_total);
      if (progress_lines) {
        fmt::print(stderr, "PROGRESS {}%\n", 100 * units / (plans.size() * graph.steps.size()));
        std::fflush(stderr);
      }
    }
  }

  // Done means no requested step failed and every requested frame's outputs exist (another
  // task may have made some). A failed step whose old output exists is a failure all the same:
  // that output is not what the step would now make from its inputs.
  std::vector<int> incomplete;
  for (std::size_t f = 0; f < plans.size(); ++f)
    if (failed_frames.count(plans[f].frame) || !frame_complete(graph, plans[f].frame))
      incomplete.push_back(plans[f].frame);
  if (!context.quiet)
    fmt::print(stderr, "crease run: {} frame{}, {} step run{} done, {} skipped, {} failed\n",
               frames.size(), frames.size() == 1 ? "" : "s", ran, ran == 1 ? "" : "s", skipped,
               failures.size());
  if (!incomplete.empty())
    throw Error(worst(failures),
                fmt::format("{}: {} of {} frame{} unfinished{}", graph.file.string(),
                            incomplete.size(), frames.size(), frames.size() == 1 ? "" : "s",
                            numbered ? ": " + frame_set_text(incomplete) : std::string()));
}

}  // namespace

void add_run_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand(
      "run",
      "Run a pipeline graph (GRAPH.json: steps that are Crease operations) over a frame set, in "
      "dependency order; frames whose outputs exist are skipped unless --force");
  sub->add_option("graph", o->graph, "GRAPH.json")->required();
  sub->add_option("--frames", o->frames,
                  "Frames to run: 1001-1100, 1-100x2, 1,5,10-20 (needed when paths hold frame "
                  "tokens)");
  sub->add_flag("--resume", o->resume,
                "Skip the steps whose outputs exist (the default; kept for scripts that say so)");
  sub->add_flag("--force", o->force, "Run every step of every frame again");
  sub->add_option("--threads", o->threads,
                  "Worker threads (default: every core); results are the same for any number")
      ->check(kNonNegative);
  sub->add_option("--chunk", o->chunk,
                  "With --task: the set is cut into chunks of N frames (how farm tasks share it)")
      ->check(kPositive);
  sub->add_option("--task", o->task, "With --chunk: run chunk I only, counting from 0")
      ->check(kNonNegative);
  CLI::Option* first =
      sub->add_option("--first", o->first, "With --last: run the frames of the set from F to L");
  CLI::Option* last = sub->add_option("--last", o->last, "With --first: the last frame to run");
  sub->callback([o, first, last, &context] {
    o->has_first = first->count() > 0;
    o->has_last = last->count() > 0;
    run_graph(*o, context);
  });
}

}  // namespace crease
