// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace crease::demo {

/// The errors of a finished demo run (in the working folder, the demo's) against the sample
/// capture's truth, as summary.json holds them:
/// - "triangulation": 3D marker error (mm; RMS and max over every expression's markers; how many
///   were left out);
/// - "fit": the fitted faces' vertex distance to the true faces (mm), over the vertices the front
///   camera sees inside the capture's front mask;
/// - "sfs", "sfs_single_light": angular error (degrees) inside the front mask of the normals from
///   photometric stereo and from the single-light formula, per expression and mean;
/// - "examples": per example, the baked detail against the true detail map, as the angle between
///   normalize((0, 0, 1) + D) for each (tangent space), over the texels where the truth deflects
///   the normal by more than 1° and the bake saw the face; beside it the truth's own deflection
///   there, the error of using no detail, and the error of the detail the single-light normals
///   give;
/// - "weights": the held-out expression's solved weights, the true ones and the largest and total
///   differences;
/// - "held_out": the synthesized detail against the truth, measured as the examples are;
/// - "relight": per light, the RMS difference from the truth render (ACEScg, RGB, over pixels
///   every render covers) of the renders with no detail and with the synthesized detail; the RMS
///   of the true detail's effect on the image (truth minus the true mesh without detail) and the
///   RMS error of the synthesized detail's effect (synthesized minus no detail, both on the
///   fitted mesh, so the mesh's misfit cancels) against it; the truth's mean value for scale.
nlohmann::ordered_json measure_errors();

/// summary.json as lines for the terminal.
std::string summary_text(const nlohmann::ordered_json& summary);

}  // namespace crease::demo
