// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "pipeline/farm_job.h"

namespace crease {

/// Who a job belongs to in OpenCue's terms: every job spec names a show, a shot and a user.
struct OpenCueOwner {
  std::string show, shot, user;
};

/// The OpenCue job spec (XML for Cuebot, DTD cjsl-1.12) of a farm job: one Render layer whose
/// range is the frame set and whose chunk is job.chunk; each task runs `crease run` on the frames
/// between #FRAME_START# and #FRAME_END#, the first and last frame of its chunk, which OpenCue
/// substitutes before RQD runs the command through a shell. Threads come from CUE_THREADS (RQD
/// sets it to the cores booked; `cores` is job.cpus when given). OpenCue's own job-level
/// `maxretries` caps the retries; it retries any failed task.
std::string opencue_job_spec(const FarmJob& job, const OpenCueOwner& owner);

/// `text` with XML's five special characters as entities, for element text and attributes.
std::string xml_escape(const std::string& text);

}  // namespace crease
