// SPDX-License-Identifier: Apache-2.0
#include "io/weights_file.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/json_file.h"
#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

// A QP on the simplex returns its zeros to within rounding; such values are zero, not negative.
constexpr double kRoundingNegative = -1e-12;
constexpr double kSumTolerance = 1e-6;

WeightVector read_vector(const JsonValue& weights, const std::vector<std::string>& names,
                         const WeightsReadOptions& options) {
  if (!weights.json().is_object())
    weights.fail("expected an object of name: weight, e.g. {\"neutral\": 0.3, \"smile\": 0.7}");
  std::vector<std::string> unknown;
  for (const auto& [name, _] : weights.json().items())
    if (std::find(names.begin(), names.end(), name) == names.end()) unknown.push_back(name);
  if (!unknown.empty())
    weights.fail(fmt::format("unknown name{} {}; the expression space (EXAMPLES.json) has {}",
                             unknown.size() == 1 ? "" : "s", fmt::join(unknown, ", "),
                             fmt::join(names, ", ")));
  WeightVector v;
  v.values.assign(names.size(), 0.0);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!weights.has(names[i])) continue;
    double c = weights[names[i]].number();
    if (c < 0 && c >= kRoundingNegative) c = 0;
    if (c < 0) weights[names[i]].fail(fmt::format("the weight {} is negative; weights are ≥ 0", c));
    v.values[i] = c;
  }
  double sum = 0;
  for (double c : v.values) sum += c;
  if (!std::isfinite(sum))
    weights.fail(fmt::format("the weights sum to more than a number can hold ({})", sum));
  if (options.normalize) {
    if (!(sum > 0)) weights.fail("every weight is 0, so they cannot be normalized to sum to 1");
    for (double& c : v.values) c /= sum;
  } else if (std::abs(sum - 1) > kSumTolerance) {
    weights.fail(
        fmt::format("the weights sum to {}, not 1; pass --normalize to rescale them", sum));
  }
  return v;
}

std::optional<double> read_residual(const JsonValue& holder) {
  if (!holder.has("residual")) return std::nullopt;
  JsonValue r = holder["residual"];
  double value = r.number();
  if (value < 0) r.fail(fmt::format("the residual {} is negative", value));
  return value;
}

nlohmann::ordered_json vector_json(const std::vector<std::string>& names, const WeightVector& v,
                                   const std::string& target) {
  if (v.values.size() != names.size())
    throw_processing(
        fmt::format("{}: {} weights for {} names", target, v.values.size(), names.size()));
  nlohmann::ordered_json weights = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < names.size(); ++i) weights[names[i]] = v.values[i];
  return weights;
}

}  // namespace

Weights read_weights_file(const fs::path& path, const std::vector<std::string>& names,
                          const WeightsReadOptions& options) {
  return weights_from_json(read_json_file(path), path, names, options);
}

Weights weights_from_json(const nlohmann::json& document, const fs::path& source,
                          const std::vector<std::string>& names,
                          const WeightsReadOptions& options) {
  const JsonValue root(source, document, "");
  root.require_object({"weights", "residual", "regions"});
  Weights w;
  w.names = names;
  w.global = read_vector(root["weights"], names, options);
  w.global.residual = read_residual(root);
  if (root.has("regions"))
    for (const JsonValue& region : root["regions"].array(1)) {
      region.require_object({"mask", "weights", "residual"});
      WeightVector v = read_vector(region["weights"], names, options);
      v.residual = read_residual(region);
      if (region.has("mask")) v.mask = region["mask"].string("a mask file name (a string)");
      w.regions.push_back(std::move(v));
    }
  return w;
}

void write_weights_file(AtomicOutput& out, const Weights& weights) {
  const std::string target = out.target().string();
  nlohmann::ordered_json document = nlohmann::ordered_json::object();
  document["weights"] = vector_json(weights.names, weights.global, target);
  if (weights.global.residual) document["residual"] = *weights.global.residual;
  if (!weights.regions.empty()) {
    nlohmann::ordered_json regions = nlohmann::ordered_json::array();
    for (const WeightVector& v : weights.regions) {
      nlohmann::ordered_json region = nlohmann::ordered_json::object();
      if (!v.mask.empty()) region["mask"] = v.mask;
      region["weights"] = vector_json(weights.names, v, target);
      if (v.residual) region["residual"] = *v.residual;
      regions.push_back(std::move(region));
    }
    document["regions"] = std::move(regions);
  }
  write_json_text(out.temporary(), target, document);
  out.commit();
}

}  // namespace crease
