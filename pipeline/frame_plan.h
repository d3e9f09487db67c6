// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include "io/pipeline_graph.h"

namespace crease {

/// The files of one step at one frame: each argument's patterns with the frame's tokens expanded,
/// resolved against the graph's folder (absolute, lexically normal).
struct StepFiles {
  std::vector<std::vector<std::filesystem::path>> inputs;   ///< one entry per step.inputs
  std::vector<std::vector<std::filesystem::path>> outputs;  ///< one entry per step.outputs
};

StepFiles step_files(const PipelineGraph& graph, const PipelineStep& step, int frame);

/// What `crease run` does with one step at one frame.
struct PlannedStep {
  std::size_t step = 0;            ///< index into graph.steps
  StepFiles files;                 ///< at this frame
  std::vector<std::size_t> after;  ///< the planned steps (indices into FramePlan::steps) whose
                                   ///< outputs it reads; all come before it
  bool run = true;                 ///< false: its outputs exist and none of `after` runs
};

struct FramePlan {
  int frame = 0;
  std::vector<PlannedStep> steps;  ///< dependency order; ties keep the graph's order
};

/// Orders the graph's steps for each frame and decides which run, after checking everything that
/// can be checked before any work. Throws BadInput naming the graph file, the JSON path and the
/// frame for:
/// - an output pattern without a frame token when there is more than one frame (every frame
///   would write the same file);
/// - two steps, or two arguments, writing the same file, or a step reading a file it writes;
/// - a cycle (the message lists the steps in it);
/// - an input that no step writes and that does not exist on disk (checked for the steps that
///   will run: a finished frame whose plate has since been archived is not an error).
/// A step runs when `force` is set, when one of its outputs is missing, when a step it reads
/// from runs (its inputs are being remade), or when one of its inputs was modified after its
/// oldest output (make's rule: an output left from before its inputs were remade is stale, not
/// a result); otherwise it is skipped. A step's inputs are matched
/// to other steps' outputs by the expanded, normalised path, per frame.
std::vector<FramePlan> plan_frames(const PipelineGraph& graph, const std::vector<int>& frames,
                                   bool force);

/// plan_frames one frame at a time: `visit` gets each frame's plan, in the set's order, to keep
/// (move it away) or to drop when it returns. The same checks and the same plans, with one frame's
/// in memory rather than the whole set's (about a kilobyte a frame and step): what `crease farm
/// submit` checks a set of millions of frames with. Throws as plan_frames does, at the first frame
/// with a problem; `visit` has seen the frames before it.
void for_each_frame_plan(const PipelineGraph& graph, const std::vector<int>& frames, bool force,
                         const std::function<void(FramePlan&)>& visit);

/// True when every output of every step exists at `frame`: what `crease run`'s exit status and
/// a farm task's "is this frame done" both mean by a finished frame.
bool frame_complete(const PipelineGraph& graph, int frame);

}  // namespace crease
