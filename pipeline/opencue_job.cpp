// SPDX-License-Identifier: Apache-2.0
#include "pipeline/opencue_job.h"

#include <fmt/format.h>

#include "pipeline/frame_chunks.h"
#include "pipeline/job_text.h"

namespace crease {

namespace {

constexpr const char* kThreads = "\"${CUE_THREADS:-0}\"";

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string opencue_job_spec(const FarmJob& job, const OpenCueOwner& owner) {
  // Every value is checked, though only the graph and the executable reach the command: no show,
  // shot, user or name needs a control character or a #TOKEN#, and the rule is simpler whole.
  for (const JobText& value : {JobText{"the job name (--name)", job.name},
                               {"the graph path", job.graph.string()},
                               {"--executable", job.executable.string()},
                               {"--show", owner.show},
                               {"--shot", owner.shot},
                               {"--user", owner.user}}) {
    require_no_control_characters(value);
    require_unicode_text(value, "OpenCue's job spec (XML)");
    refuse_substitution_tokens(value, '#', '#', "OpenCue");
  }
  // The tokens are plain words for the shell once OpenCue has put the frame numbers in.
  const std::string command = shell_command(
      task_command_by_range(job, "#FRAME_START#", "#FRAME_END#", kThreads), {kThreads});
  std::string cores = job.cpus > 0 ? fmt::format("        <cores>{}</cores>\n", job.cpus) : "";
  return fmt::format(
      R"(<?xml version="1.0"?>
<!DOCTYPE spec PUBLIC "SPI Cue Specification Language" "http://localhost:8080/spcue/dtd/cjsl-1.12.dtd">
<spec>
  <facility>local</facility>
  <show>{show}</show>
  <shot>{shot}</shot>
  <user>{user}</user>
  <job name="{name}">
    <paused>False</paused>
    <maxretries>{retries}</maxretries>
    <layers>
      <layer name="crease_run" type="Render">
        <cmd>{cmd}</cmd>
        <range>{frames}</range>
        <chunk>{chunk}</chunk>
{cores}      </layer>
    </layers>
  </job>
</spec>
)",
      fmt::arg("name", xml_escape(job.name)), fmt::arg("frames", frame_set_text(job.frames)),
      fmt::arg("chunk", job.chunk), fmt::arg("show", xml_escape(owner.show)),
      fmt::arg("shot", xml_escape(owner.shot)), fmt::arg("user", xml_escape(owner.user)),
      fmt::arg("retries", job.max_retries), fmt::arg("cmd", xml_escape(command)),
      fmt::arg("cores", cores));
}

}  // namespace crease
