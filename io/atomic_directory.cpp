// SPDX-License-Identifier: Apache-2.0
#include "io/atomic_directory.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <system_error>

#include <fmt/format.h>
#include <unistd.h>

#include "io/atomic_output.h"
#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

fs::path hidden_sibling(const fs::path& target, const char* kind) {
  return target.parent_path() /
         fmt::format(".{}.crease-{}-{}", target.filename().string(), kind, ::getpid());
}

// Every entry under `folder` (symbolic links not followed), as generic relative paths, sorted.
std::set<std::string> entries_under(const fs::path& folder) {
  std::set<std::string> entries;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    entries.insert(it->path().lexically_relative(folder).generic_string());
  return entries;
}

// The first entry of an existing target that its manifest does not list, or "" when the folder
// is entirely an earlier output; `missing` when there is no readable manifest.
std::string first_foreign_entry(const fs::path& target, const std::string& stamp, bool& missing) {
  std::ifstream in(target / AtomicDirectory::kManifestName);
  missing = !in;
  std::set<std::string> written{AtomicDirectory::kManifestName};
  for (std::string line; std::getline(in, line);) written.insert(line);
  if (!missing && !written.count(stamp)) missing = true;
  for (const std::string& entry : entries_under(target))
    if (!written.count(entry)) return entry;
  return {};
}

}  // namespace

AtomicDirectory::AtomicDirectory(fs::path target, std::string stamp) : stamp_(std::move(stamp)) {
  if (target.empty()) throw_bad_input("no output folder named");
  // Absolute, so that the temporary stays valid if the caller changes its working folder, and
  // without a trailing separator, so that "out/" names the folder "out".
  target_ = fs::absolute(target).lexically_normal();
  if (!target_.has_filename()) target_ = target_.parent_path();
  require_writable_folder(target_);
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(target_, ec);
  if (fs::exists(status)) {
    const fs::path here = fs::current_path(ec).lexically_normal();
    const auto common = std::mismatch(target_.begin(), target_.end(), here.begin(), here.end());
    if (common.first == target_.end())
      throw_bad_input(fmt::format(
          "{}: cannot write the output folder here: the working folder is inside it, and an "
          "earlier output is replaced by renaming; name a folder elsewhere",
          target_.string()));
    if (!fs::is_directory(status))
      throw_bad_input(fmt::format(
          "{}: cannot write the output folder here: it exists and is not a folder; name a "
          "folder that does not exist yet",
          target_.string()));
    if (!fs::is_empty(target_, ec)) {
      bool no_manifest = false;
      const std::string foreign = first_foreign_entry(target_, stamp_, no_manifest);
      if (no_manifest)
        throw_bad_input(fmt::format(
            "{}: cannot write the output folder here: it holds files and is not an earlier "
            "output of this command (it has no {} listing {}); name a new folder, or empty it",
            target_.string(), kManifestName, stamp_));
      if (!foreign.empty())
        throw_bad_input(fmt::format(
            "{}: cannot replace this earlier output: it holds {}, which the command did not "
            "write there; move it out, or name a new folder",
            target_.string(), foreign));
    }
  }
  temporary_ = hidden_sibling(target_, "tmp");
  fs::remove_all(temporary_, ec);
  if (!fs::create_directory(temporary_, ec) || ec)
    throw_bad_input(fmt::format("{}: cannot create the temporary folder {}: {}", target_.string(),
                                temporary_.string(), ec.message()));
  track_temporary_folder(temporary_);
}

AtomicDirectory::~AtomicDirectory() {
  untrack_temporary_folder(temporary_);
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temporary_, ec);
  }
}

void AtomicDirectory::commit() {
  std::error_code ec;
  if (!fs::exists(temporary_ / stamp_, ec))
    throw_processing(fmt::format("{}: the output is incomplete (no {})", target_.string(), stamp_));
  {
    const std::set<std::string> written = entries_under(temporary_);
    std::ofstream manifest(temporary_ / kManifestName);
    for (const std::string& entry : written) manifest << entry << '\n';
    if (!manifest.flush())
      throw_processing(fmt::format("{}: could not write {}", target_.string(), kManifestName));
  }
  untrack_temporary_folder(temporary_);
  const fs::path previous = hidden_sibling(target_, "old");
  const bool replacing = fs::exists(target_, ec);
  if (replacing) {
    fs::remove_all(previous, ec);
    fs::rename(target_, previous, ec);
    if (ec)
      throw_processing(fmt::format("{}: could not move the earlier output aside: {}",
                                   target_.string(), ec.message()));
  }
  fs::rename(temporary_, target_, ec);
  if (ec) {
    std::error_code restore;
    if (replacing) fs::rename(previous, target_, restore);
    throw_processing(fmt::format("{}: could not move the finished folder into place: {}",
                                 target_.string(), ec.message()));
  }
  committed_ = true;
  if (replacing) fs::remove_all(previous, ec);
}

}  // namespace crease
