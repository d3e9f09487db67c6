// SPDX-License-Identifier: Apache-2.0
#pragma once

// The files of a sample capture, relative to its folder: what `crease sample-capture` writes and
// `crease demo` reads. The method's inputs are at the top and in cameras/, calibration/ and
// photos/; truth/ holds what a real capture would not have, against which the demo measures.

#include <string>

namespace crease::sample::files {

inline constexpr char kManifest[] = "CAPTURE.json";  ///< marker colour, rigid markers, expressions
inline constexpr char kGeneric[] = "generic_face.obj";
inline constexpr char kLandmarks[] = "LANDMARKS.json";
inline constexpr char kFrontCamera[] = "cameras/front.json";
inline constexpr char kLeftCamera[] = "cameras/left.json";
inline constexpr char kRightCamera[] = "cameras/right.json";
inline constexpr char kStereoCameras[] = "cameras/CAMS.json";
/// The front photos' lights, one `x y z r g b` line each (io/light_file.h; camera space): the
/// first lights photo(E, "front"), the second "front_2", the third "front_3".
inline constexpr char kFrontLights[] = "front_lights.txt";
inline constexpr char kSphere[] = "calibration/sphere.exr";
inline constexpr char kSphereMask[] = "calibration/sphere_mask.png";
/// Where the front photos show the face well enough for shape from shading.
inline constexpr char kFrontMask[] = "front_mask.png";
/// The markers' names and places in the neutral left and right photos (name,x,y).
inline constexpr char kLeftLayout[] = "layout_left.csv";
inline constexpr char kRightLayout[] = "layout_right.csv";
/// The held-out expression's true weights over the expression space (WEIGHTS.json).
inline constexpr char kTruthWeights[] = "truth/held_out_weights.json";

/// photos/EXPRESSION_VIEW.exr, VIEW one of front, front_2, front_3 (the front camera under
/// each light), left, right (scene-linear ACEScg). The held-out expression, whose detail the demo
/// synthesizes from its markers, has left and right only.
inline std::string photo(const std::string& expression, const std::string& view) {
  return "photos/" + expression + "_" + view + ".exr";
}
/// The true 3D markers (name,x,y,z; mm).
inline std::string truth_markers(const std::string& expression) {
  return "truth/" + expression + "_markers.csv";
}
/// The true face mesh (the subject in the expression, on the generic's grid and UVs).
inline std::string truth_mesh(const std::string& expression) {
  return "truth/" + expression + ".obj";
}
/// The true detail: a UV difference map in tangent space (sample/expressions.h's detail_map).
inline std::string truth_detail(const std::string& expression) {
  return "truth/" + expression + "_detail.exr";
}
/// The true normals the front camera sees (camera space, A = 1 where the face covers a pixel),
/// for the expressions with front photos.
inline std::string truth_normals(const std::string& expression) {
  return "truth/" + expression + "_front_normals.exr";
}

}  // namespace crease::sample::files
