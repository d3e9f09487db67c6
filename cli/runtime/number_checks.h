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

/// A closed range with the same kind of message ("--albedo-sigma: must be 0 to 30, got 40");
/// --help shows it as [min to max].
CLI::Validator in_range(double min, double max);

/// Adds a check to every floating-point option of `app` and its subcommands (CLI11's FLOAT
/// type, one value or several) that refuses nan and inf, which CLI11 itself parses as numbers:
/// no setting means anything at nan. Call once per root, after every option is defined.
void require_finite_numbers(CLI::App& app);

}  // namespace crease
