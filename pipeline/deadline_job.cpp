// SPDX-License-Identifier: Apache-2.0
#include "pipeline/deadline_job.h"

#include <fmt/format.h>

#include "nodes/error.h"
#include "pipeline/frame_chunks.h"

namespace crease {

namespace {

/// The info files are lines of Key=Value and Arguments has no escape for a double quote.
const std::string& passable(const std::string& word) {
  if (word.find('"') != std::string::npos || word.find('\n') != std::string::npos)
    throw_bad_input(
        fmt::format("'{}': Deadline's CommandLine plugin cannot pass an argument "
                    "holding a double quote or a line break",
                    word));
  return word;
}

/// One argument as the CommandLine plugin's Arguments line passes it on: bare, or in double
/// quotes when it holds a space.
std::string argument_text(const std::string& word) {
  passable(word);
  return word.find_first_of(" \t") == std::string::npos ? word : fmt::format("\"{}\"", word);
}

}  // namespace

DeadlineFiles deadline_job_files(const FarmJob& job) {
  const std::vector<std::string> words = task_command_by_range(
      job, "<STARTFRAME>", "<ENDFRAME>", job.cpus > 0 ? std::to_string(job.cpus) : "");
  std::vector<std::string> arguments;
  for (std::size_t i = 1; i < words.size(); ++i) arguments.push_back(argument_text(words[i]));

  DeadlineFiles files;
  files.job_info = fmt::format(
      "Plugin=CommandLine\n"
      "Name={}\n"
      "Comment=Crease: {} over frames {}\n"
      "Frames={}\n"
      "ChunkSize={}\n"
      "OverrideTaskFailureDetection=True\n"
      "FailureDetectionTaskErrors={}\n",
      job.name, job.graph.string(), frame_set_text(job.frames), frame_set_text(job.frames),
      job.chunk, job.max_retries + 1);
  files.plugin_info = fmt::format(
      "Executable={}\n"
      "Arguments={}\n"
      "StartupDirectory={}\n"
      "ShellExecute=False\n"
      "SingleFramesOnly=False\n",
      passable(words[0]), fmt::join(arguments, " "), passable(job.folder.string()));
  return files;
}

}  // namespace crease
