// SPDX-License-Identifier: Apache-2.0
#include "nodes/detail/blend_detail.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "nodes/image/parallel.h"

namespace crease {

namespace {

constexpr const char* kOp = "blend_detail";
// Pixels per block: 8 RGBA pixels are 32 floats, four AVX registers of accumulator, small enough
// to stay in registers across the loop over maps.
constexpr int kBlockPixels = 8;
constexpr int kLanes = 4 * kBlockPixels;

float unit_clamp(float v) {
  return v > 0 ? (v < 1 ? v : 1.0f) : 0.0f;  // NaN gives 0
}

bool packed_rgba(const ConstImageView& view) {
  return view.channels() == 4 && view.pixel_stride() == std::ptrdiff_t(4 * sizeof(float));
}

/// What the blend reads: the maps some region uses, their weights (regions × used maps) and, per
/// region, which of them carry its validity. No masks: one region, mask 1.
struct Plan {
  std::vector<ConstImageView> maps;
  std::vector<float> weights;
  std::vector<std::vector<int>> uses;
  std::span<const ConstImageView> masks;
};

Plan make_plan(const ImageView& dst, std::span<const ConstImageView> details,
               std::span<const ConstImageView> masks,
               const std::vector<std::vector<float>>& weights, const Rect& region) {
  require_covers(dst, region, kOp, "destination");
  if (dst.channels() < 4)
    throw_processing(fmt::format("{}: the destination needs 4 channels", kOp));
  for (std::size_t i = 0; i < details.size(); ++i) {
    require_covers(details[i], region, kOp, "detail");
    if (details[i].channels() < 4)
      throw_processing(fmt::format("{}: detail map {} has {} channels; difference maps have 4", kOp,
                                   i + 1, details[i].channels()));
  }
  for (const ConstImageView& mask : masks) require_covers(mask, region, kOp, "region mask");
  for (std::size_t r = 0; r < weights.size(); ++r) {
    if (weights[r].size() != details.size())
      throw_bad_input(fmt::format("{}: {} weight(s) for {} detail map(s)", kOp, weights[r].size(),
                                  details.size()));
    for (std::size_t i = 0; i < weights[r].size(); ++i)
      if (!std::isfinite(weights[r][i]))
        throw_bad_input(fmt::format("{}: the weight of detail map {} is {}; weights are finite",
                                    kOp, i + 1, weights[r][i]));
  }

  Plan plan;
  plan.masks = masks;
  plan.uses.resize(weights.size());
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < details.size(); ++i)
    if (std::any_of(weights.begin(), weights.end(), [&](const auto& w) { return w[i] != 0; })) {
      for (std::size_t r = 0; r < weights.size(); ++r)
        if (weights[r][i] != 0) plan.uses[r].push_back(int(used.size()));
      used.push_back(i);
      plan.maps.push_back(details[i]);
    }
  for (const auto& w : weights)
    for (std::size_t i : used) plan.weights.push_back(w[i]);
  return plan;
}

/// part = Σ_j w_j d_j and lowest = min(1, min_j d_j) over the maps `uses`, lane by lane, with
/// the sums in the maps' order. Local arrays in, so the compiler keeps them in registers.
inline void weighted_sum(float (&part)[kLanes], float (&lowest)[kLanes],
                         const std::vector<const float*>& block, const std::vector<int>& uses,
                         const float* weights) {
  std::fill_n(part, kLanes, 0.0f);
  std::fill_n(lowest, kLanes, 1.0f);
  for (int j : uses) {
    const float w = weights[j];
    const float* d = block[std::size_t(j)];
    for (int k = 0; k < kLanes; ++k) part[k] += w * d[k];
    for (int k = 0; k < kLanes; ++k) lowest[k] = d[k] < lowest[k] ? d[k] : lowest[k];
  }
}

/// One row's blocks of 8 pixels: gathers (for strided views and the last, partial block),
/// accumulates Σ c D and the validity lane by lane, then stores. Every lane sees the same
/// operations in the same order wherever its block starts, so tiles match the whole.
template <bool kRegional>
void blend_rows(const ImageView& dst, const Plan& plan, const Rect& region, int y0, int y1) {
  const std::size_t n = plan.maps.size(), regions = plan.uses.size();
  std::vector<float> gathered(n * kLanes);
  std::vector<const float*> block(n);
  bool packed_maps = true;
  for (const ConstImageView& map : plan.maps) packed_maps = packed_maps && packed_rgba(map);
  const bool packed_dst = packed_rgba(dst);

  std::vector<const float*> rows(n);
  for (int y = y0; y < y1; ++y) {
    for (std::size_t j = 0; j < n; ++j) rows[j] = plan.maps[j].pixel(region.x0, y);
    for (int x = region.x0; x < region.x1; x += kBlockPixels) {
      const int count = std::min(kBlockPixels, region.x1 - x);
      if (packed_maps && count == kBlockPixels) {
        for (std::size_t j = 0; j < n; ++j) block[j] = rows[j] + 4 * (x - region.x0);
      } else {
        for (std::size_t j = 0; j < n; ++j) {
          float* g = &gathered[j * kLanes];
          std::fill(g, g + kLanes, 0.0f);
          for (int p = 0; p < count; ++p) std::memcpy(g + 4 * p, plan.maps[j].pixel(x + p, y), 16);
          block[j] = g;
        }
      }

      float acc[kLanes], valid[kLanes];
      if constexpr (!kRegional) {
        weighted_sum(acc, valid, block, plan.uses[0], plan.weights.data());
      } else {
        std::fill_n(acc, kLanes, 0.0f);
        std::fill_n(valid, kLanes, 0.0f);
        for (std::size_t r = 0; r < regions; ++r) {
          float m[kBlockPixels] = {};
          bool any = false;
          for (int p = 0; p < count; ++p) {
            m[p] = unit_clamp(plan.masks[r].pixel(x + p, y)[0]);
            any = any || m[p] > 0;
          }
          // A pixel outside a region takes nothing from it (not even a NaN), so skipping a block
          // the region does not touch changes no bit: acc is never −0, adding +0 is exact.
          if (!any) continue;
          float part[kLanes], lowest[kLanes];
          weighted_sum(part, lowest, block, plan.uses[r], &plan.weights[r * n]);
          for (int p = 0; p < kBlockPixels; ++p) {
            if (!(m[p] > 0)) continue;
            for (int c = 0; c < 4; ++c) {
              acc[4 * p + c] += m[p] * part[4 * p + c];
              valid[4 * p + c] += m[p] * lowest[4 * p + c];
            }
          }
        }
      }
      for (int p = 0; p < kBlockPixels; ++p) {
        acc[4 * p + 3] = valid[4 * p + 3];
        // A non-finite input (or a sum that overflows) makes the pixel invalid rather than a
        // valid NaN: the sum of the three is non-finite exactly when one of them is or overflows.
        if (!std::isfinite(acc[4 * p] + acc[4 * p + 1] + acc[4 * p + 2]))
          std::fill_n(acc + 4 * p, 4, 0.0f);
      }

      if (packed_dst && count == kBlockPixels) {
        std::memcpy(dst.pixel(x, y), acc, sizeof acc);
      } else {
        for (int p = 0; p < count; ++p) std::memcpy(dst.pixel(x + p, y), acc + 4 * p, 16);
      }
    }
  }
}

}  // namespace

void blend_detail(const ImageView& dst, std::span<const ConstImageView> details, const Rect& region,
                  const BlendDetailOptions& options) {
  const Plan plan = make_plan(dst, details, {}, {options.weights}, region);
  parallel_rows(region, [&](int y0, int y1) { blend_rows<false>(dst, plan, region, y0, y1); });
}

void blend_detail_regions(const ImageView& dst, std::span<const ConstImageView> details,
                          std::span<const ConstImageView> masks, const Rect& region,
                          const RegionalBlendOptions& options) {
  if (masks.empty()) throw_bad_input(fmt::format("{}: a regional blend needs a region mask", kOp));
  if (options.weights.size() != masks.size())
    throw_bad_input(fmt::format("{}: {} weight vector(s) for {} region mask(s)", kOp,
                                options.weights.size(), masks.size()));
  const Plan plan = make_plan(dst, details, masks, options.weights, region);
  parallel_rows(region, [&](int y0, int y1) { blend_rows<true>(dst, plan, region, y0, y1); });
}

double region_mask_sum_error(std::span<const ConstImageView> masks, const Rect& region) {
  for (const ConstImageView& mask : masks) require_covers(mask, region, kOp, "region mask");
  if (masks.empty() || region.empty()) return 0;
  std::vector<double> row_error(std::size_t(region.height()), 0.0);
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      double worst = 0;
      for (int x = region.x0; x < region.x1; ++x) {
        double sum = 0;
        for (const ConstImageView& mask : masks) sum += unit_clamp(mask.pixel(x, y)[0]);
        if (sum > 0) worst = std::max(worst, std::abs(sum - 1));
      }
      row_error[std::size_t(y - region.y0)] = worst;
    }
  });
  return *std::max_element(row_error.begin(), row_error.end());
}

}  // namespace crease
