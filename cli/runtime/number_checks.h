// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <CLI/App.hpp>

namespace crease {

/// Option checks for numbers, in place of CLI11's PositiveNumber and NonNegativeNumber, whose
/// messages print the whole range up to the largest double ("Value 0 not in range 0.000000 to
/// 179769313486231570814527423731704356798070567525844996598917476803157260780028538760589...").
/// These say "--spp: must be positive, got 0". --help shows them as POSITIVE and NONNEGATIVE.
extern const CLI::Validator kPositive;
extern const CLI::Validator kNonNegative;

}  // namespace crease
