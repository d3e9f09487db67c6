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
/// job.max_retries + 1. Arguments are quoted with double quotes where they hold spaces.
///
/// The files are Key=Value lines without escapes, so throws BadInput, naming the value (the graph
/// path, --executable...), for one holding a control character (a line break would add a key),
/// bytes that are not UTF-8, anything shaped like the plugin's tokens, `<WORD>` (<STARTFRAME%4>,
/// <QUOTE>: Deadline would replace it in the path), a double quote (the plugin's Arguments have
/// no escape for one) or a space together with a final backslash (the backslash would escape
/// the closing quote).
DeadlineFiles deadline_job_files(const FarmJob& job);

}  // namespace crease
