// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace crease {

/// A farm job as every engine sees it: which graph, which frames, how they are cut into tasks
/// (pipeline/frame_chunks.h) and what each task runs. The engines (slurm_job.h, opencue_job.h,
/// deadline_job.h) only say it in their own files.
struct FarmJob {
  std::string name;                  ///< letters, digits, `_`, `-`, `.` (every engine takes those)
  std::filesystem::path executable;  ///< the `crease` program the farm's machines run (absolute)
  std::filesystem::path graph;       ///< GRAPH.json, absolute: tasks start in other folders
  std::vector<int> frames;           ///< ascending, each once
  int chunk = 1;                     ///< frames per task
  int max_retries = 3;               ///< further attempts of a failed task after its first
  int cpus = 0;                      ///< cores per task; 0 leaves it to the engine
  std::string partition;             ///< Slurm partition (OpenCue/Deadline: unused)
  std::filesystem::path folder;      ///< where the job's files and its logs go (absolute)

  std::size_t task_count() const;
};

/// `crease run` for the task an engine names by its index (0 to task_count()-1, as Slurm array
/// indices): `EXE run GRAPH --frames SET --chunk N --task INDEX [--threads THREADS]`. `index` and
/// `threads` are given as the engine writes them ("${SLURM_ARRAY_TASK_ID}"); an empty `threads`
/// leaves --threads out. `crease run` works out the task's frames (chunk_frames).
std::vector<std::string> task_command_by_index(const FarmJob& job, const std::string& index,
                                               const std::string& threads);

/// `crease run` for the task an engine names by its first and last frame (OpenCue, Deadline):
/// `EXE run GRAPH --frames SET --first=FIRST --last=LAST [--threads THREADS]`, running the frames
/// of the set between the two (frames_between).
std::vector<std::string> task_command_by_range(const FarmJob& job, const std::string& first,
                                               const std::string& last, const std::string& threads);

/// True when `word` is not empty and holds only ASCII letters, digits and `/._-+=:,@%`: no POSIX
/// shell and no `#SBATCH` line gives any of them a meaning, so it needs no quotes in either.
bool plain_shell_word(std::string_view word);

/// `word` quoted for a POSIX shell: as it is when it is a plain word, otherwise in single quotes
/// (a quote inside becomes '\''), inside which a shell expands nothing: $, `, ;, spaces, * and
/// line breaks are all plain text there. The engines refuse control characters before they get
/// here (job_text.h), since a line break would still end a line of the files around the command.
std::string shell_quote(const std::string& word);

/// `words` as one shell command line: each quoted, except those listed in `expanded`, which the
/// shell must expand (an engine's variables, written in double quotes by the caller).
std::string shell_command(const std::vector<std::string>& words,
                          const std::vector<std::string>& expanded = {});

}  // namespace crease
