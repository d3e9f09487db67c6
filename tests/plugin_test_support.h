// SPDX-License-Identifier: Apache-2.0
#pragma once

// What the OpenFX node tests share: inputs written for the `crease` program, half-resolution
// copies for render scale 0.5, and comparisons of the bundle's output with the program's.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "nodes/image/image.h"
#include "tests/ofx_host/test_host.h"

namespace crease::test {

/// Writes `pixels` as a float EXR (data window = its bounds) with these channel names.
std::filesystem::path write_exr(const std::filesystem::path& path, const ConstImageView& pixels,
                                std::vector<std::string> channels = {"R", "G", "B", "A"},
                                const std::string& colorspace = "");

/// The 2 × 2 box mean (bounds halved; they must be even): the host's proxy image.
Image half_resolution(const ConstImageView& image);

/// The largest absolute difference over the four channels of `region` (NaN against a number,
/// or a number against NaN, counts as infinite), and how many samples differ at all.
struct Difference {
  double max = 0;
  long differing = 0;
};
Difference compare(const ConstImageView& a, const ConstImageView& b, const Rect& region);

/// The absolute tolerance for a mode: float modes compare the nodes' own arithmetic, so 0
/// unless `float_tolerance` says the computation is not bit-reproducible; a half-depth mode
/// adds half's rounding of the output (2^-11 relative) times `magnitude` (its inputs are
/// rounded for the program too: at_scale()).
double mode_tolerance(const ofx_host::RenderMode& mode, double float_tolerance, double magnitude);

/// Reads the program's output EXR's first four channels (R, G, B, A; A = 1 for an RGB file).
Image read_rgba(const std::filesystem::path& path);

/// A full-resolution test image as the host holds it in `mode`: halved for render scale 0.5,
/// with its `top` halved too (rows and tops are even in these tests), and rounded to half
/// floats when the mode's host works in half, so that the program reads what the node reads.
ofx_host::InputImage at_scale(const Image& full, int top, const ofx_host::RenderMode& mode,
                              ofx_host::ImageLayout layout = {});
int top_at_scale(int top, const ofx_host::RenderMode& mode);

/// For every standard mode: renders `make_run(mode)` through the test host, runs the program
/// on the same inputs (`cli(mode, run)` returns its output EXR) and expects the two outputs to
/// cover the same pixels (a sloppy host's frame may differ: its output is 0 beyond the
/// program's, and they are compared where both are) and agree within
/// mode_tolerance(mode, float_tolerance, magnitude).
/// Returns the largest difference seen per mode, for the test's own expectations.
std::vector<double> expect_matches_cli(
    const std::function<ofx_host::NodeRun(const ofx_host::RenderMode&)>& make_run,
    const std::function<std::filesystem::path(const ofx_host::RenderMode&,
                                              const ofx_host::NodeRun&)>& cli,
    double float_tolerance, double magnitude);

}  // namespace crease::test
