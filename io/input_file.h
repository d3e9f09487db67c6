// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace crease {

/// The largest text input Crease reads whole (JSON, OBJ, markers, lights): 1 GiB, far beyond
/// any mesh or graph it has a use for, so that a runaway file is an error, not an allocation.
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t(1) << 30;

/// Throws a BadInput Error naming `path` unless it is a regular file (symbolic links followed):
/// "no such file", "is a folder, not a(n) WHAT", or "is not a regular file (a device, pipe or
/// socket), not a(n) WHAT" (/dev/zero, a FIFO: reading them never ends or never starts), or
/// larger than `max_bytes` ("is N bytes; a WHAT is at most M"). `what` names what the caller
/// wanted ("lights file", "OBJ file", "image").
void require_input_file(const std::filesystem::path& path, std::string_view what,
                        std::uintmax_t max_bytes = kMaxTextFileBytes);

/// require_input_file, then the file opened for reading in binary mode (BadInput if it cannot
/// be).
std::ifstream open_input_file(const std::filesystem::path& path, std::string_view what);

/// require_input_file, then the whole file's bytes (BadInput if reading fails).
std::string read_input_file(const std::filesystem::path& path, std::string_view what);

}  // namespace crease
