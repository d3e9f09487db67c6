// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>

namespace crease {

/// A folder of outputs that appears whole or not at all (AtomicOutput's guarantee for a command
/// whose result is many files, such as `crease demo` and `crease sample-capture`): everything is
/// written into a hidden temporary folder beside the target, `.NAME.crease-tmp-PID`, which
/// commit() renames onto the target.
///
/// The target may be a folder that does not exist, an empty folder, or a previous output of the
/// same command, which commit() replaces. A previous output is recognised by its `stamp` file
/// (e.g. summary.json) and by Crease's list of what it wrote there, kManifestName, which commit()
/// writes: the folder is replaced only if everything in it is on that list (a file someone added
/// since, or a folder that merely holds a file named like the stamp, is never deleted). Anything
/// else (a file, a folder of other things, the working folder or one holding it) is refused at
/// construction with BadInput naming what it holds, as is a parent folder that does not exist or
/// is not writable. Destroying it without commit()
/// removes the temporary folder and everything in it, and so does a termination signal
/// (remove_unfinished_temporaries).
class AtomicDirectory {
 public:
  /// The hidden file in a committed folder that lists, one relative path per line, every file
  /// and folder the command wrote there.
  static constexpr const char* kManifestName = ".crease-written";

  AtomicDirectory(std::filesystem::path target, std::string stamp);
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  const std::filesystem::path& target() const { return target_; }
  /// Where to write (absolute); it exists from construction.
  const std::filesystem::path& temporary() const { return temporary_; }
  /// Moves the finished folder into place (a previous output is moved aside first and removed
  /// after). Throws Processing when the temporary lacks its stamp or a rename fails.
  void commit();

 private:
  std::filesystem::path target_, temporary_;
  std::string stamp_;
  bool committed_ = false;
};

}  // namespace crease
