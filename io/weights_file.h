// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/atomic_output.h"

namespace crease {

/// One weight vector over the expression space: c_i ≥ 0, Σ c_i = 1.
struct WeightVector {
  std::vector<double> values;      ///< one per Weights::names entry, in that order
  std::optional<double> residual;  ///< the solve's residual cost at these weights, when known
  /// Regions only: the region's mask as EXAMPLES.json names it, so a weights file cannot be
  /// blended with a different set of regions unnoticed. Empty: not recorded.
  std::string mask;
};

/// The contents of a WEIGHTS.json (docs/formats/weights.md):
///
///     {"weights": {"neutral": 0.2, "brow_raise": 0.8}, "residual": 0.0013}
///
/// with an optional per-region extension, for an EXAMPLES.json with "regions":
///
///     {"weights": {...}, "residual": r,
///      "regions": [{"mask": "forehead.exr", "weights": {...}, "residual": r0}, ...]}
///
/// "regions" has one entry per region of EXAMPLES.json, in its order; each holds that region's
/// weight vector (solved on the region's markers) and, optionally, its mask as EXAMPLES.json
/// writes it and its residual. The top-level "weights" stay the whole-face solve, so a reader
/// that knows nothing of regions still gets a valid blend; a regional blend uses "regions".
/// A name absent from a "weights" object has weight 0; "residual" is optional on reading.
struct Weights {
  std::vector<std::string> names;  ///< "neutral", then the examples: the expression space's order
  WeightVector global;
  std::vector<WeightVector> regions;
};

struct WeightsReadOptions {
  /// Rescale each weight vector to sum to 1 instead of rejecting one that does not.
  bool normalize = false;
};

/// Reads a WEIGHTS.json over the expression space `names` ("neutral" and the example names).
/// Every weight vector is validated: names must be among `names` (the unknown ones are listed);
/// weights must be finite and ≥ 0 (a solver's rounding down to −1e-12 is taken as 0); they must
/// sum to 1 within 1e-6 unless `options.normalize`, which divides by the sum (then a positive
/// sum is required). Throws BadInput naming the file and the place ("W.json: regions[1].weights:
/// ..."; line:column for a syntax error), also for a missing file, unknown keys, a repeated key
/// and a residual that is not a finite number ≥ 0.
Weights read_weights_file(const std::filesystem::path& path, const std::vector<std::string>& names,
                          const WeightsReadOptions& options = {});

/// The same contents already parsed (a Python dict, say): validated as read_weights_file does,
/// with `source` naming them in messages in the file's place.
Weights weights_from_json(const nlohmann::json& document, const std::filesystem::path& source,
                          const std::vector<std::string>& names,
                          const WeightsReadOptions& options = {});

/// Writes `weights` through `out` and commits it: names in `weights.names` order, values and
/// residuals to full double precision (they read back identically), "residual" only when known,
/// "regions" only when there are any. Throws Processing when a vector's size differs from the
/// names'.
void write_weights_file(AtomicOutput& out, const Weights& weights);

}  // namespace crease
