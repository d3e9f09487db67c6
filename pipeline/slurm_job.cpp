// SPDX-License-Identifier: Apache-2.0
#include "pipeline/slurm_job.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "io/frame_set.h"
#include "io/message_value.h"
#include "io/text_list.h"
#include "nodes/error.h"
#include "pipeline/frame_chunks.h"
#include "pipeline/job_text.h"

namespace crease {

namespace {

constexpr const char* kIndex = "\"${SLURM_ARRAY_TASK_ID}\"";
constexpr const char* kThreads = "\"${SLURM_CPUS_PER_TASK:-0}\"";

/// Slurm's array index lists ("2-3", "4,6-9", "0-15:4", with a "%N" throttle) as indices.
std::vector<int> array_indices(std::string text) {
  if (auto percent = text.find('%'); percent != std::string::npos) text.resize(percent);
  std::replace(text.begin(), text.end(), ':', 'x');
  text.erase(std::remove(text.begin(), text.end(), '['), text.end());
  text.erase(std::remove(text.begin(), text.end(), ']'), text.end());
  try {
    return parse_frame_set(text);
  } catch (const std::exception&) {
    return {};
  }
}

std::map<std::string, std::string> key_values(const std::string& line) {
  std::map<std::string, std::string> values;
  std::istringstream words(line);
  for (std::string word; words >> word;)
    if (auto eq = word.find('='); eq != std::string::npos && eq > 0)
      values.emplace(word.substr(0, eq), word.substr(eq + 1));
  return values;
}

/// One `#SBATCH --OPTION=VALUE` line. sbatch splits these lines into words itself (not bash,
/// for which they are comments): blanks separate words, double or single quotes group them, a
/// backslash makes the next character plain, and an unquoted # ends the line. So a value that is
/// not a plain word goes in double quotes with each backslash and double quote escaped, which
/// POSIX shells read the same way. sbatch also takes "hetjob" or "packjob" anywhere in an
/// `#SBATCH` line (in any case, quoted or not) to start another component of a heterogeneous
/// job, so a value holding either is refused.
std::string sbatch_directive(std::string_view option, const JobText& value) {
  std::string lower = value.text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* word : {"hetjob", "packjob"})
    if (lower.find(word) != std::string::npos)
      throw_bad_input(
          fmt::format("{} {}: sbatch reads '{}' in an #SBATCH line as the start of "
                      "another job; choose another value",
                      value.what, quote_for_message(value.text), word));
  if (plain_shell_word(value.text)) return fmt::format("#SBATCH --{}={}\n", option, value.text);
  std::string quoted = "\"";
  for (char c : value.text) {
    if (c == '\\' || c == '"') quoted += '\\';
    quoted += c;
  }
  return fmt::format("#SBATCH --{}={}\"\n", option, quoted);
}

/// `value` as plain text in an sbatch filename pattern (--output): each % doubled, since %x, %A,
/// %j... are replaced. A backslash anywhere in a pattern turns every replacement off, which would
/// send all tasks' logs to one file, so a value holding one is refused.
std::string filename_pattern_text(const JobText& value) {
  if (value.text.find('\\') != std::string::npos)
    throw_bad_input(
        fmt::format("{} {}: holds a backslash, which turns off sbatch's %x/%A/%a "
                    "names in --output (every task would write one log)",
                    value.what, quote_for_message(value.text)));
  std::string text;
  for (char c : value.text) text += c == '%' ? std::string("%%") : std::string(1, c);
  return text;
}

}  // namespace

std::string slurm_batch_script(const FarmJob& job) {
  const JobText name{"the job name (--name)", job.name},
      graph{"the graph path", job.graph.string()},
      executable{"--executable", job.executable.string()},
      folder{"the job folder (--out)", job.folder.string()},
      partition{"--partition", job.partition};
  for (const JobText* value : {&name, &graph, &executable, &folder, &partition})
    require_no_control_characters(*value);
  const std::string command =
      shell_command(task_command_by_index(job, kIndex, kThreads), {kIndex, kThreads});
  std::string script = "#!/bin/bash\n";
  // Comments for bash, ended only by a line break, which the values cannot hold.
  script += fmt::format(
      "# Crease farm job {}: {} over frames {}, {} task(s) of {} frame(s).\n"
      "# Written by `crease farm submit`; submit it with `sbatch {}.sbatch`.\n",
      job.name, graph.text, frame_set_text(job.frames), job.task_count(), job.chunk, job.name);
  script += sbatch_directive("job-name", name);
  script += fmt::format("#SBATCH --array=0-{}\n", job.task_count() - 1);
  script += sbatch_directive("output",
                             {folder.what, filename_pattern_text(folder) + "/logs/%x-%A_%a.log"});
  script += "#SBATCH --open-mode=append\n";
  script += "#SBATCH --requeue\n";
  script += sbatch_directive("chdir", folder);
  if (!job.partition.empty()) script += sbatch_directive("partition", partition);
  if (job.cpus > 0) script += fmt::format("#SBATCH --cpus-per-task={}\n", job.cpus);
  script += fmt::format(
      R"SH(
# Slurm requeues without limit, so each task counts its own restarts and requeues itself only
# below the cap, and only for exit 75 (transient) or a death by signal (128 + the signal).
max_retries={0}
restarts=${{SLURM_RESTART_COUNT:-0}}
task=${{SLURM_ARRAY_TASK_ID}}
echo "crease farm: task $task attempt $((restarts + 1)) of $((max_retries + 1)) on $(hostname)"
{1}
status=$?
if [ "$status" -eq 75 ] || [ "$status" -gt 128 ]; then
  if [ "$restarts" -lt "$max_retries" ]; then
    echo "crease farm: task $task exited $status; requeueing it (retry $((restarts + 1)) of $max_retries)"
    scontrol requeue "${{SLURM_ARRAY_JOB_ID}}_$task" && exit "$status"
    echo "crease farm: task $task: scontrol requeue failed; the task fails"
  else
    echo "crease farm: task $task exited $status after $max_retries retries; it fails"
  fi
fi
exit "$status"
)SH",
      job.max_retries, command);
  return script;
}

std::vector<SlurmTask> parse_scontrol_jobs(const std::string& text) {
  std::vector<SlurmTask> tasks;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    auto values = key_values(line);
    if (!values.count("JobState")) continue;
    SlurmTask task;
    task.indices =
        values.count("ArrayTaskId") ? array_indices(values["ArrayTaskId"]) : std::vector<int>{0};
    task.state = values["JobState"];
    task.restarts = std::atoi(values["Restarts"].c_str());
    task.exit_code = values["ExitCode"];
    task.nodes = values["NodeList"] == "(null)" ? "" : values["NodeList"];
    task.reason = values["Reason"] == "None" ? "" : values["Reason"];
    tasks.push_back(std::move(task));
  }
  return tasks;
}

std::vector<SlurmTask> parse_sacct_jobs(const std::string& text) {
  std::map<std::string, SlurmTask> by_id;  // the last attempt of each, and how many there were
  std::vector<std::string> order;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::vector<std::string_view> fields_view = split_list(line, '|');
    const std::vector<std::string> fields(fields_view.begin(), fields_view.end());
    if (fields.size() < 4 || fields[0].empty()) continue;
    const std::string& id = fields[0];
    const std::size_t underscore = id.find('_');
    auto [it, inserted] = by_id.try_emplace(id);
    if (inserted) {
      order.push_back(id);
      it->second.indices = underscore == std::string::npos
                               ? std::vector<int>{0}
                               : array_indices(id.substr(underscore + 1));
    } else {
      ++it->second.restarts;
    }
    it->second.state =
        std::string(split_list(fields[1], ' ').front());  // "CANCELLED by 0" → CANCELLED
    it->second.exit_code = fields[2];
    it->second.nodes = fields[3] == "None assigned" ? "" : fields[3];
  }
  std::vector<SlurmTask> tasks;
  for (const std::string& id : order) tasks.push_back(by_id[id]);
  return tasks;
}

std::string slurm_status_text(const std::string& job_id, const std::vector<SlurmTask>& tasks) {
  std::map<std::string, std::size_t> by_state;
  std::size_t total = 0;
  for (const SlurmTask& t : tasks) {
    by_state[t.state] += t.indices.size();
    total += t.indices.size();
  }
  std::vector<std::string> counts;
  for (const auto& [state, n] : by_state) counts.push_back(fmt::format("{} {}", n, state));
  std::string text = fmt::format("Slurm job {}: {} task{}: {}\n", job_id, total,
                                 total == 1 ? "" : "s", fmt::join(counts, ", "));
  std::vector<const SlurmTask*> listed;
  for (const SlurmTask& t : tasks)
    if (t.state != "COMPLETED" || t.restarts > 0) listed.push_back(&t);
  std::sort(listed.begin(), listed.end(),
            [](const SlurmTask* a, const SlurmTask* b) { return a->indices < b->indices; });
  for (const SlurmTask* t : listed) {
    std::string line = fmt::format("  task {}: {}", frame_set_text(t->indices), t->state);
    if (!t->reason.empty()) line += fmt::format(" ({})", t->reason);
    if (t->restarts > 0)
      line += fmt::format(", restarted {} time{}", t->restarts, t->restarts == 1 ? "" : "s");
    if (!t->exit_code.empty() && t->state != "PENDING" && t->state != "RUNNING")
      line += fmt::format(", exit {}", t->exit_code);
    if (!t->nodes.empty()) line += fmt::format(", on {}", t->nodes);
    text += line + "\n";
  }
  return text;
}

}  // namespace crease
