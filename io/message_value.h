// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <string_view>

namespace crease {

/// `value` as an error message quotes it: in single quotes, with line breaks, tabs, other control
/// characters and bytes that are not UTF-8 written as escapes (\n, \r, \t, \xNN), so a hostile
/// value cannot forge lines in a log or a terminal; a value longer than 200 bytes is cut to its
/// first 160, followed by how long it is (`'/shots/aaaa'... (10485763 bytes)`), so a message stays
/// a message however large the value (a frame set or a path from a file can be megabytes).
std::string quote_for_message(std::string_view value);

}  // namespace crease
