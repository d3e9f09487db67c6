// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

#include "nodes/error.h"

namespace crease::fuzz {

/// This process's own folder for the files a target reads, removed when the process exits
/// normally (libFuzzer's end of a bounded run, the replay's return from main), so that runs do
/// not pile folders up in the temporary directory; a crash leaves it, beside libFuzzer's copy of
/// the input.
class Folder {
 public:
  Folder()
      : path_(std::filesystem::temp_directory_path() /
              ("crease-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~Folder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  Folder(const Folder&) = delete;
  Folder& operator=(const Folder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline const std::filesystem::path& folder() {
  static const Folder f;
  return f.path();
}

/// Writes `bytes` to `name` in folder(); returns the path.
inline std::filesystem::path write_file(std::string_view name, std::string_view bytes) {
  const std::filesystem::path path = folder() / std::string(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return path;
}

/// The bytes libFuzzer gives, written to a file named `name` in folder() (the readers take
/// paths, as the CLI does), then `read` called on it. A crease::Error is the reader refusing
/// the input, which is what bad input must get; anything else that escapes (a library's
/// exception, a crash, a sanitizer's report, an allocation past libFuzzer's limit) is a
/// finding, and aborts so that libFuzzer keeps the input.
inline void read_as_file(const std::uint8_t* data, std::size_t size, std::string_view name,
                         const std::function<void(const std::filesystem::path&)>& read) {
  const std::filesystem::path path =
      write_file(name, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    read(path);
  } catch (const Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "escaped: %s\n", e.what());
    std::abort();
  }
}

}  // namespace crease::fuzz
