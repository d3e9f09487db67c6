// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "io/pipeline_graph.h"
#include "pipeline/frame_plan.h"

namespace crease {

/// A pipeline step as a command line of the subcommand it names, run in this process
/// (cli/runtime/operations.h): a step is exactly `crease OP ARGS...`, with the same checks,
/// defaults, messages and outputs.
class StepCommands {
 public:
  /// Checks every step's op and argument names against the subcommands; throws BadInput naming
  /// the graph file and the JSON path: an op that is no operation (or `run`, `farm`), an op with
  /// subcommands of its own given without one (`markers`), a key the subcommand does not have, a
  /// file given to a flag, a flag given a value, one argument named twice, and `frames` (the run
  /// owns the frames).
  explicit StepCommands(const PipelineGraph& graph);

  /// The step's command line at one frame (without the program's name): the op's words, its
  /// options (`--long=VALUE`, so values that start with '-' stay values), then `--` and its
  /// positionals in the subcommand's order.
  std::vector<std::string> arguments(std::size_t step, const StepFiles& files) const;

  /// Parses the step's command line without running it: BadInput naming the graph file, the step
  /// and what the subcommand objects to (a missing required argument, a value out of range).
  void check(std::size_t step, const StepFiles& files) const;

  /// Runs the step (its own progress lines off): a fresh set of subcommands parses the command
  /// line and runs the op. Throws what the op throws.
  void run(std::size_t step, const StepFiles& files) const;

 private:
  /// One argument of a step, resolved: which list it comes from and how it is written.
  struct Binding {
    enum class From { Inputs, Outputs, Parameters } from;
    std::size_t index;  ///< into the step's inputs, outputs or parameters
    std::string name;   ///< "--mask", or the positional's name
    bool positional;
    std::size_t position;  ///< among the subcommand's positionals
  };

  const PipelineGraph& graph_;
  std::vector<std::vector<Binding>> bindings_;  ///< per step
};

}  // namespace crease
