// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "pipeline/farm_job.h"

namespace crease {

/// A Deadline submission: the job info file and the plugin info file that
/// `deadlinecommand JOB_INFO PLUGIN_INFO` takes, for Deadline's CommandLine plugin.
struct DeadlineFiles {
  std::string job_info, plugin_info;
};

/// The Deadline files of a farm job: Frames is the frame set and ChunkSize job.chunk; each task
/// runs `crease run` on the frames between <STARTFRAME> and <ENDFRAME>, the first and last frame
/// of its chunk, which Deadline substitutes in the plugin's Arguments. Retries: Deadline requeues
/// a failed task until it has failed FailureDetectionTaskErrors times, so that is
/// job.max_retries + 1. Arguments are quoted with double quotes where they hold spaces; a path
/// holding a double quote cannot be written (BadInput).
DeadlineFiles deadline_job_files(const FarmJob& job);

}  // namespace crease
