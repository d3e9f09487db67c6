// SPDX-License-Identifier: Apache-2.0
// A pipeline graph through everything `crease run` does before it runs a step: the graph's
// reader, each step bound to its subcommand's arguments (StepCommands), and each step's command
// line at frame 1 parsed by that subcommand (check), as `crease run` checks every step before
// the first one runs.
#include "cli/runtime/step_command.h"
#include "io/pipeline_graph.h"
#include "pipeline/frame_plan.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace crease;
  fuzz::read_as_file(data, size, "GRAPH.json", [](const std::filesystem::path& p) {
    const PipelineGraph graph = read_pipeline_graph(p);
    const StepCommands commands(graph);
    for (std::size_t s = 0; s < graph.steps.size(); ++s)
      commands.check(s, step_files(graph, graph.steps[s], 1));
  });
  return 0;
}
