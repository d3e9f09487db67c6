// SPDX-License-Identifier: Apache-2.0
#include "pipeline/frame_plan.h"

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "io/frame_set.h"
#include "io/message_value.h"
#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

bool file_exists(const fs::path& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

// True when an existing input was modified after the oldest output (make's rule): the outputs
// were made from older inputs, such as an upstream step's output redone by a run in which this
// step then failed, or a plate replaced since. Called once every output exists.
bool outputs_older_than_inputs(const StepFiles& files) {
  std::error_code ec;
  std::optional<fs::file_time_type> oldest;
  for (const auto& paths : files.outputs)
    for (const fs::path& path : paths) {
      const fs::file_time_type t = fs::last_write_time(path, ec);
      if (ec) return true;
      if (!oldest || t < *oldest) oldest = t;
    }
  if (!oldest) return false;
  for (const auto& paths : files.inputs)
    for (const fs::path& path : paths) {
      const fs::file_time_type t = fs::last_write_time(path, ec);
      if (!ec && t > *oldest) return true;
    }
  return false;
}

std::vector<std::vector<fs::path>> expand(const PipelineGraph& graph,
                                          const std::vector<StepArgument>& arguments, int frame) {
  std::vector<std::vector<fs::path>> files;
  for (const StepArgument& argument : arguments) {
    std::vector<fs::path>& paths = files.emplace_back();
    for (const std::string& pattern : argument.values)
      paths.push_back(graph.resolve(expand_frame_path(pattern, frame)));
  }
  return files;
}

[[noreturn]] void fail(const PipelineGraph& graph, const std::string& where,
                       const std::string& problem) {
  throw_bad_input(fmt::format("{}: {}: {}", graph.file.string(), where, problem));
}

void require_frame_tokens(const PipelineGraph& graph, std::size_t frame_count) {
  if (frame_count <= 1) return;
  for (const PipelineStep& step : graph.steps)
    for (const StepArgument& output : step.outputs)
      for (const std::string& pattern : output.values)
        if (!has_frame_token(pattern))
          fail(graph, output.where,
               fmt::format("{} has no frame token (####, @, %04d or $F4) but the run has {} "
                           "frames: every frame would write the same file",
                           quote_for_message(pattern), frame_count));
}

/// Where each file of the frame is written: path → (step, output argument).
struct Producer {
  std::size_t step, argument;
};

std::map<fs::path, Producer> producers(const PipelineGraph& graph,
                                       const std::vector<StepFiles>& files, int frame) {
  std::map<fs::path, Producer> made;
  for (std::size_t s = 0; s < files.size(); ++s)
    for (std::size_t a = 0; a < files[s].outputs.size(); ++a)
      for (const fs::path& path : files[s].outputs[a]) {
        auto [it, inserted] = made.emplace(path, Producer{s, a});
        if (!inserted) {
          const StepArgument& other = graph.steps[it->second.step].outputs[it->second.argument];
          fail(graph, graph.steps[s].outputs[a].where,
               fmt::format("frame {} writes {}, which {} also writes; every file must have one "
                           "writer",
                           frame, quote_for_message(path.string()), other.where));
        }
      }
  return made;
}

/// The steps of a cycle among `remaining` (steps left with unmet dependencies), in order.
std::vector<std::size_t> find_cycle(const std::vector<std::vector<std::size_t>>& readers_of,
                                    const std::vector<bool>& remaining) {
  // Every remaining step has a remaining predecessor, so walking predecessors must repeat.
  std::vector<std::vector<std::size_t>> from(readers_of.size());
  for (std::size_t s = 0; s < readers_of.size(); ++s)
    for (std::size_t r : readers_of[s])
      if (remaining[s] && remaining[r]) from[r].push_back(s);
  std::size_t at =
      std::size_t(std::find(remaining.begin(), remaining.end(), true) - remaining.begin());
  std::vector<std::size_t> walk;
  std::vector<std::ptrdiff_t> seen_at(readers_of.size(), -1);
  while (seen_at[at] < 0) {
    seen_at[at] = std::ptrdiff_t(walk.size());
    walk.push_back(at);
    at = from[at].front();
  }
  std::vector<std::size_t> cycle(walk.begin() + seen_at[at], walk.end());
  std::reverse(cycle.begin(), cycle.end());  // producer before reader
  return cycle;
}

FramePlan plan_frame(const PipelineGraph& graph, int frame, bool force) {
  const std::size_t n = graph.steps.size();
  std::vector<StepFiles> files;
  for (const PipelineStep& step : graph.steps) files.push_back(step_files(graph, step, frame));
  const std::map<fs::path, Producer> made = producers(graph, files, frame);

  // Edges: producer → reader, once per pair.
  std::vector<std::vector<std::size_t>> readers_of(n), read_from(n);
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t a = 0; a < files[s].inputs.size(); ++a)
      for (const fs::path& path : files[s].inputs[a]) {
        auto it = made.find(path);
        if (it == made.end()) continue;
        const std::size_t p = it->second.step;
        if (p == s)
          fail(graph, graph.steps[s].inputs[a].where,
               fmt::format("frame {}: the step reads {}, which it writes itself "
                           "(Crease never overwrites an input)",
                           frame, quote_for_message(path.string())));
        if (std::find(read_from[s].begin(), read_from[s].end(), p) == read_from[s].end()) {
          read_from[s].push_back(p);
          readers_of[p].push_back(s);
        }
      }

  // Kahn's algorithm, always taking the first ready step in the graph's order, so the order is
  // the graph's wherever the dependencies allow.
  std::vector<std::size_t> unmet(n), order;
  for (std::size_t s = 0; s < n; ++s) unmet[s] = read_from[s].size();
  std::vector<bool> placed(n, false);
  while (order.size() < n) {
    std::size_t next = n;
    for (std::size_t s = 0; s < n && next == n; ++s)
      if (!placed[s] && unmet[s] == 0) next = s;
    if (next == n) {
      std::vector<bool> remaining(n);
      for (std::size_t s = 0; s < n; ++s) remaining[s] = !placed[s];
      std::vector<std::string> names;
      for (std::size_t s : find_cycle(readers_of, remaining))
        names.push_back(graph.steps[s].label());
      names.push_back(names.front());
      throw_bad_input(
          fmt::format("{}: the steps form a cycle: {} (each reads a file the one "
                      "before it writes)",
                      graph.file.string(), fmt::join(names, " -> ")));
    }
    placed[next] = true;
    order.push_back(next);
    for (std::size_t r : readers_of[next]) --unmet[r];
  }

  FramePlan plan;
  plan.frame = frame;
  std::vector<std::size_t> position(n);
  for (std::size_t i = 0; i < n; ++i) position[order[i]] = i;
  for (std::size_t s : order) {
    PlannedStep planned;
    planned.step = s;
    planned.files = std::move(files[s]);
    for (std::size_t p : read_from[s]) planned.after.push_back(position[p]);
    std::sort(planned.after.begin(), planned.after.end());
    bool run = force;
    for (std::size_t p : planned.after) run = run || plan.steps[p].run;
    for (const auto& paths : planned.files.outputs)
      for (const fs::path& path : paths) run = run || !file_exists(path);
    run = run || outputs_older_than_inputs(planned.files);
    planned.run = run;
    if (run) {
      const PipelineStep& step = graph.steps[s];
      for (std::size_t a = 0; a < planned.files.inputs.size(); ++a)
        for (std::size_t v = 0; v < planned.files.inputs[a].size(); ++v) {
          const fs::path& path = planned.files.inputs[a][v];
          if (!made.count(path) && !file_exists(path))
            fail(graph, step.inputs[a].where,
                 fmt::format("{} is no step's output and does not exist (frame {}: {})",
                             quote_for_message(step.inputs[a].values[v]), frame,
                             quote_for_message(path.string())));
        }
    }
    plan.steps.push_back(std::move(planned));
  }
  return plan;
}

}  // namespace

StepFiles step_files(const PipelineGraph& graph, const PipelineStep& step, int frame) {
  return {expand(graph, step.inputs, frame), expand(graph, step.outputs, frame)};
}

std::vector<FramePlan> plan_frames(const PipelineGraph& graph, const std::vector<int>& frames,
                                   bool force) {
  std::vector<FramePlan> plans;
  plans.reserve(frames.size());
  for_each_frame_plan(graph, frames, force,
                      [&](FramePlan& plan) { plans.push_back(std::move(plan)); });
  return plans;
}

void for_each_frame_plan(const PipelineGraph& graph, const std::vector<int>& frames, bool force,
                         const std::function<void(FramePlan&)>& visit) {
  require_frame_tokens(graph, frames.size());
  for (int frame : frames) {
    FramePlan plan = plan_frame(graph, frame, force);
    visit(plan);
  }
}

bool frame_complete(const PipelineGraph& graph, int frame) {
  for (const PipelineStep& step : graph.steps)
    for (const auto& paths : step_files(graph, step, frame).outputs)
      for (const fs::path& path : paths)
        if (!file_exists(path)) return false;
  return true;
}

}  // namespace crease
