// SPDX-License-Identifier: Apache-2.0
#include "io/atomic_output.h"

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <system_error>

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec_a, ec_b;
  fs::path ca = fs::weakly_canonical(a, ec_a), cb = fs::weakly_canonical(b, ec_b);
  if (!ec_a && !ec_b && ca == cb) return true;
  std::error_code ec;
  return fs::equivalent(a, b, ec);  // hard links; false (with ec set) when either is missing
}

fs::path temporary_name(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // The target's extension is kept last so tools that pick a format by name still can.
  return target.parent_path() / fmt::format(".{}.crease-tmp-{}-{}{}", target.stem().string(),
                                            ::getpid(), counter++, target.extension().string());
}

/// The temporaries of the outputs alive now. The mutex is held by remove_unfinished_temporaries
/// until the process ends, so no output registers, commits or removes its file past that point.
struct LiveTemporaries {
  std::mutex mutex;
  std::set<fs::path> paths;
  std::map<fs::path, fs::path> targets;  ///< of each temporary in `paths`
  std::set<fs::path> folders;            ///< AtomicDirectory's, removed with everything in them
};

LiveTemporaries& live_temporaries() {
  static LiveTemporaries* live = new LiveTemporaries;  // never destroyed: used until exit
  return *live;
}

}  // namespace

std::size_t remove_unfinished_temporaries() {
  LiveTemporaries& live = live_temporaries();
  live.mutex.lock();  // kept: see LiveTemporaries
  std::size_t removed = 0;
  for (const fs::path& path : live.paths) {
    std::error_code ec;
    removed += fs::remove(path, ec) ? 1 : 0;
  }
  for (const fs::path& folder : live.folders) {
    std::error_code ec;
    removed += fs::remove_all(folder, ec) > 0 ? 1 : 0;
  }
  return removed;
}

void track_temporary_folder(const fs::path& folder) {
  LiveTemporaries& live = live_temporaries();
  std::lock_guard lock(live.mutex);
  live.folders.insert(folder);
}

void untrack_temporary_folder(const fs::path& folder) {
  LiveTemporaries& live = live_temporaries();
  std::lock_guard lock(live.mutex);
  live.folders.erase(folder);
}

void require_writable_folder(const fs::path& target) {
  fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw_bad_input(fmt::format(
        "{}: cannot write: {}", target.string(),
        fs::exists(folder, ec) ? fmt::format("'{}' is not a folder", folder.string())
                               : fmt::format("the folder '{}' does not exist", folder.string())));
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw_bad_input(fmt::format("{}: cannot write: the folder '{}' is not writable",
                                target.string(), folder.string()));
}

AtomicOutput::AtomicOutput(fs::path target, const std::vector<fs::path>& inputs)
    : target_(std::move(target)) {
  if (target_.empty()) throw_bad_input("no output file named");
  for (const fs::path& input : inputs)
    if (same_file(target_, input))
      throw_bad_input(
          fmt::format("{}: the output is the input file '{}'; Crease never overwrites "
                      "an input, choose another output name",
                      target_.string(), input.string()));
  require_writable_folder(target_);
  std::error_code ec;
  if (fs::is_directory(target_, ec))
    throw_bad_input(fmt::format("{}: cannot write: it is a folder", target_.string()));
  temporary_ = temporary_name(target_);
  LiveTemporaries& live = live_temporaries();
  std::lock_guard lock(live.mutex);
  for (const auto& [temporary, other] : live.targets)
    if (same_file(target_, other))
      throw_bad_input(fmt::format(
          "{}: is also another output of this command ('{}'); give each output its own name",
          target_.string(), other.string()));
  live.paths.insert(temporary_);
  live.targets.emplace(temporary_, target_);
}

AtomicOutput::~AtomicOutput() {
  LiveTemporaries& live = live_temporaries();
  std::lock_guard lock(live.mutex);
  if (!committed_) {
    std::error_code ec;
    fs::remove(temporary_, ec);
  }
  live.paths.erase(temporary_);
  live.targets.erase(temporary_);
}

void AtomicOutput::commit() {
  // Flush the data before the rename makes it visible, so a crash cannot leave a named but empty
  // frame that a resumed job would skip.
  if (int fd = ::open(temporary_.c_str(), O_RDONLY); fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  finished_ = true;
  if (!held_) rename_into_place();
}

void AtomicOutput::hold() {
  held_ = true;
}

void AtomicOutput::release() {
  if (!finished_)
    throw_processing(fmt::format("{}: released before it was written", target_.string()));
  if (!committed_) rename_into_place();
}

void AtomicOutput::rename_into_place() {
  LiveTemporaries& live = live_temporaries();
  std::lock_guard lock(live.mutex);
  std::error_code ec;
  fs::rename(temporary_, target_, ec);
  if (ec)
    throw_processing(fmt::format("{}: could not move the finished file into place: {}",
                                 target_.string(), ec.message()));
  committed_ = true;
  live.paths.erase(temporary_);
  live.targets.erase(temporary_);
}

void AtomicOutput::commit_text(std::string_view text) {
  {
    std::ofstream file(temporary_, std::ios::binary | std::ios::trunc);
    file << text;
    file.close();
    if (!file) throw_processing(fmt::format("{}: writing failed", target_.string()));
  }
  commit();
}

}  // namespace crease
