// SPDX-License-Identifier: Apache-2.0
#pragma once

// The words for the settings that both front ends offer: `crease`'s options (the CLI11 help in
// cli/commands/*.cpp) and the OpenFX effects' parameters (the hints in plugin/effects/), so that
// a setting reads the same in a terminal and in a compositor. Each text is true for both: pixels
// are full-resolution pixels (the program's images are; an effect scales them by the host's
// render scale). What only one front end has (an option's syntax, a parameter's menu, what 0
// means for one of them) is added by that front end around the shared text.

namespace crease::setting_text {

// Shape from shading: `crease sfs` and ShapeFromShading / PhotometricStereo.

inline constexpr const char* kLight =
    "Direction toward the light, camera space (x right, y up, z toward the camera), normalised; "
    "z must be positive";
inline constexpr const char* kEstimateLight =
    "Estimate the light from the subject's silhouette (the mask) and the shading inside it (a "
    "roughly convex, matte subject)";
inline constexpr const char* kImin = "the intensity of shadow";
inline constexpr const char* kImax = "the intensity of a surface facing the light";
inline constexpr const char* kIntensity = "working-space luminance / albedo";
inline constexpr const char* kAutoRange =
    "auto: Imin, Imax from the subject's 1st and 99th percentiles (inside the mask)";
inline constexpr const char* kCalibration =
    "a calibration target under the same light: a sphere gives Imin and Imax (its mask is "
    "required), a card facing the light gives Imax";
inline constexpr const char* kGradientSigma =
    "Derivative-of-Gaussian sigma for the image gradient, full-resolution pixels; 0: central "
    "differences (1 is more accurate on photos and on detailed surfaces alike)";
inline constexpr const char* kSaturation =
    "Working-space value at or above which a pixel's colour channel is clipped (8- and 16-bit "
    "images clip at their top code always)";
inline constexpr const char* kRefine =
    "Refine the formula's normals by optimisation: brightness equation, smoothness and "
    "integrability (a height field), coarse to fine; a global solve over the whole photo";
inline constexpr const char* kRefineIterations =
    "Iterations at the finest pyramid level of the refinement (coarser levels run more)";
inline constexpr const char* kSilhouette =
    "The mask's outline is the subject's occluding contour (the whole object against a "
    "background): the refinement turns the normals there away from the camera, which settles "
    "concave against convex";
inline constexpr const char* kPriorDepth =
    "the prior shape is refined instead of the formula's per-pixel normals, so that its shading "
    "explains the photo (depths refined by Gauss-Newton, the prior kept at low frequencies, a "
    "smooth albedo fitted, markers and shadows down-weighted)";
inline constexpr const char* kPriorCamera =
    "The photo's camera (camera JSON: its K, and its image the photo's pixels)";
inline constexpr const char* kPriorIterations = "Gauss-Newton iterations of the refinement";
inline constexpr const char* kAlbedoSigma =
    "Gaussian window of the refinement's albedo fit, full-resolution pixels; 0: the "
    "calibration's albedo everywhere";
inline constexpr const char* kDenoise = "Edge-preserving (bilateral) filter of the normals";
inline constexpr const char* kDenoiseSpatial =
    "spatial sigma of the filter, in full-resolution pixels";
inline constexpr const char* kDenoiseRange =
    "range sigma of the filter, in degrees between normals";
inline constexpr const char* kAlbedoOutput = "the fitted albedo (RGB, working space)";

// Detail maps: `crease diff` / NormalDifference, `crease apply` / ApplyDetail.

inline constexpr const char* kHighpass =
    "Remove drift broader than about R pixels (Gaussian sigma R/3): R in full-resolution "
    "pixels, 0 = off";
inline constexpr const char* kStrength = "Detail strength s (1 = as measured, 0 = the base)";
inline constexpr const char* kDetailMode =
    "add: normalize(N + s D), the method's own; rnm: rotate N by s times the "
    "neutral-to-expression rotation (angle-correct at large angles)";

// The expression space: `crease blend` and `crease solve` / DetailBlend.

inline constexpr const char* kExamplesFile = "EXAMPLES.json (the expression space)";
inline constexpr const char* kMarkersFile = "Markers CSV to solve the weights for";
inline constexpr const char* kSimilarity =
    "Stabilize with rigid motion plus uniform scale (else rigid motion only)";

// Rendering: `crease render` / Relight.

inline constexpr const char* kSceneFile =
    "The scene (SCENE.json: camera, meshes, materials, lights)";
inline constexpr const char* kSamples = "Samples per pixel";
inline constexpr const char* kPreview =
    "Direct lighting only, 1 sample at pixel centres, no subsurface scattering";

}  // namespace crease::setting_text
