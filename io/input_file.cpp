// SPDX-License-Identifier: Apache-2.0
#include "io/input_file.h"

#include <sstream>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

std::string a(std::string_view what) {
  const bool vowel =
      !what.empty() && std::string_view("aeiouAEIOU").find(what[0]) != std::string_view::npos;
  return fmt::format("{} {}", vowel ? "an" : "a", what);
}

}  // namespace

void require_input_file(const fs::path& path, std::string_view what, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw_bad_input(fmt::format("{}: no such file", path.string()));
  if (fs::is_directory(status))
    throw_bad_input(fmt::format("{}: is a folder, not {}", path.string(), a(what)));
  if (!fs::is_regular_file(status))
    throw_bad_input(fmt::format("{}: is not a regular file (a device, pipe or socket), not {}",
                                path.string(), a(what)));
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > max_bytes)
    throw_bad_input(
        fmt::format("{}: is {} bytes; {} is at most {}", path.string(), bytes, a(what), max_bytes));
}

std::ifstream open_input_file(const fs::path& path, std::string_view what) {
  require_input_file(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_bad_input(fmt::format("{}: cannot be opened for reading", path.string()));
  return in;
}

std::string read_input_file(const fs::path& path, std::string_view what) {
  std::ifstream in = open_input_file(path, what);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw_bad_input(fmt::format("{}: reading failed", path.string()));
  return buffer.str();
}

}  // namespace crease
