// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

// The files of a lookdev folder (docs/formats/lookdev.md), relative to it. Camera, lighting and
// variant names are LOOKDEV.json's, which its reader limits to what can name a file.
namespace crease::lookdev::paths {

/// One render per (camera, lighting condition, variant): the scene's AOVs, as `crease render`
/// writes them.
std::string render(const std::string& camera, const std::string& lighting,
                   const std::string& variant);

/// A render's difference from the reference, by kind: "absolute" and "relative" (EXR,
/// scene-linear) and "flip" (PNG, the ꟻLIP heat map with its colour scale).
std::string difference(const std::string& camera, const std::string& lighting,
                       const std::string& variant, const std::string& kind);

inline constexpr const char* kSheet = "contact_sheet.exr";     ///< ACEScg, RGB
inline constexpr const char* kSheetPng = "contact_sheet.png";  ///< the default display view
inline constexpr const char* kMetrics = "metrics.json";        ///< only with a reference
inline constexpr const char* kReport = "index.html";           ///< the page; marks a lookdev folder

}  // namespace crease::lookdev::paths
