// SPDX-License-Identifier: Apache-2.0
// crease.run: a pipeline graph run in this process by `crease run` itself (cli/commands/run.cpp,
// through cli/runtime/operations.h), each step the subcommand it names.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "cli/runtime/operations.h"
#include "nodes/error.h"
#include "python/bindings.h"
#include "python/progress_callback.h"
#include "python/python_values.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

/// --frames's text: a frame set as the command takes it ("1001-1100", "1,5,10-20"), or a list
/// of frame numbers.
std::string frames_text(const py::handle& frames) {
  if (py::isinstance<py::str>(frames)) return frames.cast<std::string>();
  std::vector<int> numbers;
  try {
    numbers = frames.cast<std::vector<int>>();
  } catch (const py::cast_error&) {
    throw_bad_input("frames: expected a frame set (\"1001-1100\") or a list of frame numbers");
  }
  if (numbers.empty()) throw_bad_input("frames: no frames");
  return fmt::format("{}", fmt::join(numbers, ","));
}

void run(const fs::path& graph, const py::handle& frames, bool force, bool resume,
         std::optional<int> threads, std::optional<int> chunk, std::optional<long> task,
         std::optional<int> first, std::optional<int> last, bool quiet, py::object progress) {
  std::vector<std::string> args{"run"};
  if (!frames.is_none()) args.push_back("--frames=" + frames_text(frames));
  if (force) args.push_back("--force");
  if (resume) args.push_back("--resume");
  if (threads) args.push_back(fmt::format("--threads={}", *threads));
  if (chunk) args.push_back(fmt::format("--chunk={}", *chunk));
  if (task) args.push_back(fmt::format("--task={}", *task));
  if (first) args.push_back(fmt::format("--first={}", *first));
  if (last) args.push_back(fmt::format("--last={}", *last));
  args.insert(args.end(), {"--", graph.string()});
  const ProgressCallback report(std::move(progress));
  py::gil_scoped_release release;
  try {
    Operations(true).run(args, quiet, [&](std::int64_t done, std::int64_t total) {
      report.passes(int(done), int(total));
    });
  } catch (const CLI::ParseError& e) {
    throw_bad_input(fmt::format("run: {}", e.what()));
  }
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("run", &run, py::arg("graph"), py::kw_only(), py::arg("frames") = py::none(),
        py::arg("force") = false, py::arg("resume") = false, py::arg("threads") = std::nullopt,
        py::arg("chunk") = std::nullopt, py::arg("task") = std::nullopt,
        py::arg("first") = std::nullopt, py::arg("last") = std::nullopt, py::arg("quiet") = false,
        py::arg("progress") = py::none(),
        R"(Runs a pipeline graph as crease run GRAPH.json does, in this process: its steps in
dependency order, frame after frame, each the crease subcommand it names; steps whose
outputs exist are skipped unless force.

frames: a frame set ("1001-1100", "1-100x2", "1,5,10-20") or a list of frame numbers;
needed when the graph's paths hold frame tokens. threads: worker threads (default every
core). chunk with task: run chunk task (from 0) of the set cut into chunks of chunk frames;
first with last: the set's frames from first to last. quiet: no progress lines on stderr
(the command's --quiet); each failed step's message is printed there either way.
progress: called as progress(done, total) after each step of each frame (skipped ones
too), where Ctrl-C raises KeyboardInterrupt; an exception from it stops the run there,
with every finished step's outputs in place (a second run skips them).

Returns None once every requested frame's outputs exist. Raises the command's error when a
frame is unfinished: crease.TransientError if a failure was transient (worth retrying),
crease.Error if a computation failed, crease.BadInput if only the inputs were wrong; a bad
graph raises crease.BadInput before any step runs. The GIL is released for the whole run.)");
}

}  // namespace crease::python
