// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>

namespace crease {

/// A value on its way into a farm job file, and what a message calls it ("the graph path",
/// "--partition"). Every engine's writer checks each value it writes with the functions below
/// before it writes anything, and each then quotes or escapes it for its own format (slurm_job.h,
/// deadline_job.h, opencue_job.h).
struct JobText {
  std::string what;
  std::string text;
};

/// Every engine: throws BadInput when `value` holds a control character (a byte below 0x20, or
/// 0x7f). A line break would end a line of the Slurm script (a `#SBATCH` line or a comment would
/// continue as a shell command) or of Deadline's Key=Value files (adding keys), XML normalises
/// it away, and no engine's file can carry the others; no path or name needs one. The message
/// names `what`, the character and where it is.
void require_no_control_characters(const JobText& value);

/// Deadline and OpenCue: throws BadInput when `value` is not well-formed UTF-8, or holds U+FFFE or
/// U+FFFF (which XML 1.0 cannot hold). Both read their files as Unicode text, so other bytes
/// would arrive changed and the task would run on another path. `file` names the engine's file.
void require_unicode_text(const JobText& value, std::string_view file);

/// Throws BadInput when `value` holds `open` WORD `close`, WORD being one or more letters, digits,
/// `_` or `%`: the shape of the substitution tokens an engine replaces in the command it runs
/// (OpenCue's #FRAME_START#, #JOB#, #ZFRAME#...; Deadline's <STARTFRAME>, <STARTFRAME%4>,
/// <QUOTE>, <AUXFILE0>...). A path holding one would reach the task with the token replaced, so
/// the task would run on another file. The shape rather than a list: an engine's next token is
/// refused too. `engine` names the engine.
void refuse_substitution_tokens(const JobText& value, char open, char close,
                                std::string_view engine);

}  // namespace crease
