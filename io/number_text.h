// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace crease {

/// Numbers in Crease's text files (markers CSV, OBJ meshes): written so that they read back to the
/// same double, and read correctly rounded, so a file written and read again holds the same
/// values.

/// The shortest text that reads back (std::from_chars, strtod) to exactly `value`: fmt's
/// shortest round-trip form, e.g. "0.1", "-2", "1e-07", "0.30000000000000004". `value` must be
/// finite.
std::string format_number(double value);

/// The whole of `text` as a double, correctly rounded (std::from_chars), a leading '+' allowed
/// (hand-written files use it). Empty when `text` is not entirely a number. "nan" and "inf" are
/// numbers here; callers that need finite values check.
std::optional<double> parse_number(std::string_view text);

}  // namespace crease
