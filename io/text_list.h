// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string_view>
#include <vector>

namespace crease {

/// The fields of a separated list as written on a command line or in a file ("0.1,0.9",
/// "N,lights", "1,5,10-20", an sacct line with '|'): every field between separators, empty ones
/// included (",a," is three fields, "" one), in order. The views point into `text`.
std::vector<std::string_view> split_list(std::string_view text, char separator = ',');

/// `text` without leading and trailing spaces and tabs.
std::string_view trim_blanks(std::string_view text);

}  // namespace crease
