// SPDX-License-Identifier: Apache-2.0
#include "pipeline/deadline_job.h"

#include <fmt/format.h>

#include "io/message_value.h"
#include "nodes/error.h"
#include "pipeline/frame_chunks.h"
#include "pipeline/job_text.h"

namespace crease {

namespace {

constexpr const char* kFiles = "Deadline's job files";

/// Every value written into the info files. They are Key=Value lines with no escapes, so a line
/// break is refused (it would add keys such as PreJobScript); Deadline reads them as Unicode text
/// and replaces its tokens in Arguments. Arguments is split as Windows and .NET split a command
/// line, where backslashes right before a double quote escape it: a double quote cannot be passed,
/// nor a quoted word (one with a blank) that ends in a backslash. The executable and the folder
/// follow the same rules as the arguments.
void require_deadline_value(const JobText& value) {
  require_no_control_characters(value);
  require_unicode_text(value, kFiles);
  refuse_substitution_tokens(value, '<', '>', "Deadline's CommandLine plugin");
  const std::string& text = value.text;
  if (text.find('"') != std::string::npos)
    throw_bad_input(fmt::format("{} {}: Deadline's CommandLine plugin cannot pass a double quote",
                                value.what, quote_for_message(text)));
  if (text.find_first_of(" \t") != std::string::npos && !text.empty() && text.back() == '\\')
    throw_bad_input(
        fmt::format("{} {}: Deadline's CommandLine plugin cannot pass a value with a "
                    "space that ends in a backslash",
                    value.what, quote_for_message(text)));
}

/// One argument as the CommandLine plugin's Arguments line passes it on: bare, or in double
/// quotes when it holds a space or a tab (require_deadline_value has made that safe).
std::string argument_text(const std::string& word) {
  return word.find_first_of(" \t") == std::string::npos ? word : fmt::format("\"{}\"", word);
}

}  // namespace

DeadlineFiles deadline_job_files(const FarmJob& job) {
  for (const JobText& value : {JobText{"the job name (--name)", job.name},
                               {"the graph path", job.graph.string()},
                               {"--executable", job.executable.string()},
                               {"the job folder (--out)", job.folder.string()}})
    require_deadline_value(value);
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
      words[0], fmt::join(arguments, " "), job.folder.string());
  return files;
}

}  // namespace crease
