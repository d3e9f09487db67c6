// SPDX-License-Identifier: Apache-2.0
#include "cli/runtime/number_checks.h"

#include <cmath>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

namespace crease {
namespace {

// An empty string when `text` is a finite number that `accept` takes, else the message.
template <class Accept>
std::string check_number(const std::string& text, Accept accept, const char* wanted) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value))
    return "expected a number, got '" + text + "'";
  return accept(value) ? std::string() : std::string("must be ") + wanted + ", got " + text;
}

}  // namespace

const CLI::Validator kPositive(
    [](std::string& text) {
      return check_number(
          text, [](double v) { return v > 0; }, "positive");
    },
    "POSITIVE");

const CLI::Validator kNonNegative(
    [](std::string& text) {
      return check_number(
          text, [](double v) { return v >= 0; }, "0 or more");
    },
    "NONNEGATIVE");

CLI::Validator in_range(double min, double max) {
  const std::string wanted = fmt::format("{:.15g} to {:.15g}", min, max);
  return CLI::Validator(
      [min, max, wanted](std::string& text) {
        return check_number(
            text, [&](double v) { return v >= min && v <= max; }, wanted.c_str());
      },
      "[" + wanted + "]");
}

void require_finite_numbers(CLI::App& app) {
  static const CLI::Validator finite(
      [](std::string& text) {
        return check_number(
            text, [](double) { return true; }, "");
      },
      "");
  for (CLI::Option* option : app.get_options())
    if (option->get_type_name().find("FLOAT") != std::string::npos) option->check(finite);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    require_finite_numbers(*sub);
}

}  // namespace crease
