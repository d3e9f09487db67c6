// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace crease {

/// One named argument of a step: a subcommand's positional (`expression`) or option (`mask`,
/// `--mask`, `-o`), with the values it gets. Paths are patterns: they may carry frame tokens
/// (io/frame_set.h) and, when relative, are relative to the graph file's folder.
struct StepArgument {
  std::string key;                  ///< as the graph writes it
  std::vector<std::string> values;  ///< one or more; empty for a flag that is set
  bool flag = false;                ///< a parameter given as `true`: the option alone
  std::string where;                ///< JSON path, for messages: "steps[1].inputs.mask"
};

/// A step of a pipeline graph: one Crease operation (a subcommand such as `diff` or
/// `markers detect`) with its input files, output files and other parameters.
struct PipelineStep {
  std::string name;                      ///< unique in the graph
  std::vector<std::string> op;           ///< the subcommand's words: {"markers", "detect"}
  std::vector<StepArgument> inputs;      ///< files the step reads
  std::vector<StepArgument> outputs;     ///< files the step writes; at least one
  std::vector<StepArgument> parameters;  ///< everything else: numbers, names, flags
  std::string where;                     ///< "steps[1]"

  /// "detail (diff)": how logs and messages name the step.
  std::string label() const;
};

/// GRAPH.json: `{"steps": [STEP, ...]}`, each STEP
/// `{"name": "detail", "op": "diff", "inputs": {"expression": "n/expr.####.exr", "neutral":
/// "n/neutral.exr", "mask": "mask.exr"}, "outputs": {"output": "d/diff.####.exr"},
/// "params": {"highpass": 8}}`. Keys are the subcommand's own names: a positional's name, or an
/// option's long name with or without its dashes (`-o` and `--output` work too). Input and
/// output values are a path or an array of paths; parameter values a string, a number, true
/// (the flag is given; false leaves it out) or an array of strings and numbers.
struct PipelineGraph {
  std::filesystem::path file;    ///< as given, for messages
  std::filesystem::path folder;  ///< relative paths in the graph are relative to this
  std::vector<PipelineStep> steps;

  /// `pattern` as a path: relative patterns are taken from the graph's folder.
  std::filesystem::path resolve(const std::string& pattern) const;
};

/// Reads and checks GRAPH.json's structure: known keys only, a non-empty list of steps with
/// unique names (letters, digits, `_`, `-`, `.`), each with an op and at least one output. Throws
/// BadInput naming the file and the JSON path. Whether the ops and keys exist, and how the steps
/// depend on each other, is checked later against the subcommands (cli/runtime/step_command.h) and
/// the frames (pipeline/frame_plan.h).
PipelineGraph read_pipeline_graph(const std::filesystem::path& file);

}  // namespace crease
