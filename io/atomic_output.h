// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace crease {

/// The one way Crease writes a file: to a temporary name beside the target, renamed over the target
/// only when complete, so a reader (or a farm's "does the frame exist" check) never sees half a
/// file.
///
/// Construct it before the expensive work: it checks at once that the target's folder exists and is
/// writable and that the target is none of the job's inputs (by path and by identity, so links and
/// `./a.exr` vs `a.exr` are caught), and throws a BadInput Error naming the file otherwise.
/// Destroying it without commit() removes the temporary: an error leaves nothing behind. Two
/// outputs alive at once may not have the same target (by path or canonical path): `-o` and
/// `--png` naming one file are refused as BadInput, as an output that is an input is.
/// Throws BadInput naming `target` unless the folder it would go into exists, is a folder and
/// is writable: checked before any work, by every output.
void require_writable_folder(const std::filesystem::path& target);

class AtomicOutput {
 public:
  AtomicOutput(std::filesystem::path target, const std::vector<std::filesystem::path>& inputs);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::filesystem::path& target() const { return target_; }
  /// Where to write; same folder as the target (so the rename is atomic) and a hidden name.
  const std::filesystem::path& temporary() const { return temporary_; }
  /// Renames the finished temporary over the target (after hold(): only flushes it, see there).
  void commit();
  /// For a command with several outputs, committed together or not at all: after hold(),
  /// commit() (and commit_text) leave the finished temporary where it is, and release() renames
  /// it. The command writes every output, then releases each: an error while writing any leaves
  /// none of them (the renames themselves, checked before any work, are what remains).
  void hold();
  /// Renames a held, committed temporary over the target; Processing if it was not committed.
  void release();
  /// Writes `text` as the whole temporary, then commits: for the text formats (CSV, OBJ).
  /// Throws Processing naming the target when the write fails.
  void commit_text(std::string_view text);

 private:
  void rename_into_place();
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;  ///< renamed into place
  bool held_ = false, finished_ = false;
};

/// Removes the temporary of every AtomicOutput alive in this process and returns how many there
/// were, for a termination signal's handler (cli/runtime/termination.h): a process stopped by
/// SIGTERM leaves no half-written file. Outputs that try to start or finish afterwards wait for
/// ever, so call it only on the way out; an output whose rename already happened is complete and
/// kept.
std::size_t remove_unfinished_temporaries();

/// A temporary folder (AtomicDirectory's) that remove_unfinished_temporaries removes, with
/// everything in it, from track_temporary_folder() until untrack_temporary_folder(), which its
/// owner calls before it renames or removes the folder itself.
void track_temporary_folder(const std::filesystem::path& folder);
void untrack_temporary_folder(const std::filesystem::path& folder);

}  // namespace crease
