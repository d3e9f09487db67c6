// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "pipeline/farm_job.h"

namespace crease {

/// The sbatch script of a farm job: a job array with one task per chunk, indices 0 to
/// task_count()-1 (sites cap MaxArraySize, so indices count chunks, not frames), each task
/// running `crease run` on its chunk with SLURM_CPUS_PER_TASK threads. Logs go to
/// FOLDER/logs/NAME-JOBID_INDEX.log, appended to across attempts.
///
/// Retries: Slurm requeues a job whose exit code is in RequeueExit, or that `scontrol requeue`
/// names, as often as it happens. So the task counts its own restarts (SLURM_RESTART_COUNT, which
/// Slurm sets on every restart) and requeues itself with `scontrol requeue JOBID_INDEX` only while
/// they are fewer than job.max_retries, and only when `crease run` exited 75 (transient) or was
/// killed by a signal (above 128: the OOM killer, a lost node); bad input (2) and processing
/// errors (1) fail at once. A requeued task waits Slurm's requeue delay (AuthInfo's cred_expire,
/// 120 s by default) before it can start again.
///
/// Values: the command's words are quoted for bash (shell_quote), and the `#SBATCH` lines' values
/// (job name, folder, partition) for sbatch, which splits those lines itself: a value that is not
/// a plain word goes in double quotes, its backslashes and double quotes escaped. Throws BadInput,
/// naming the value (the graph path, --partition...), for one holding a control character (a
/// line break would end a comment or an `#SBATCH` line and start a shell command), a partition,
/// name or folder holding "hetjob" or "packjob" (sbatch would start another job there), or a
/// folder holding a backslash (it turns off the %-names of the log files in --output; a % is
/// written as %%).
std::string slurm_batch_script(const FarmJob& job);

/// One array task, or a group of tasks Slurm reports together (pending ones not yet split off).
struct SlurmTask {
  std::vector<int> indices;  ///< array indices
  std::string state;         ///< COMPLETED, PENDING, RUNNING, FAILED, ...
  int restarts = 0;          ///< times it was requeued
  std::string exit_code;     ///< "0:0" (status:signal), empty when unknown
  std::string nodes;         ///< where it ran or runs
  std::string reason;        ///< why it is pending, when it is
};

/// The tasks in `scontrol show job --oneliner JOBID` output (one `Key=Value ...` line per task).
std::vector<SlurmTask> parse_scontrol_jobs(const std::string& text);

/// The tasks in `sacct --jobs JOBID --allocations --duplicates --noheader --parsable2
/// --format=JobID,State,ExitCode,NodeList` output: one line per attempt, so a requeued task has
/// several and its restarts are counted from them.
std::vector<SlurmTask> parse_sacct_jobs(const std::string& text);

/// A few lines for people: the task count by state, then each task that is not COMPLETED or was
/// restarted, with its state, reason, restarts, exit code and nodes.
std::string slurm_status_text(const std::string& job_id, const std::vector<SlurmTask>& tasks);

}  // namespace crease
