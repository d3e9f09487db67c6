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
///
/// Every value is written as XML text (xml_escape) and the command's words are quoted for the
/// shell (shell_quote). Throws BadInput, naming the value (--show, the graph path...), for one
/// holding a control character, bytes that are not UTF-8 or a character XML cannot hold
/// (job_text.h), or anything shaped like OpenCue's tokens, `#WORD#`, which Cuebot would replace
/// in the command (a graph at /shots/#JOB#/graph.json would become another path).
std::string opencue_job_spec(const FarmJob& job, const OpenCueOwner& owner);

/// `text` with XML's five special characters as entities, for element text and attributes.
/// `text` must be UTF-8 without control characters (opencue_job_spec checks that first).
std::string xml_escape(const std::string& text);

}  // namespace crease
