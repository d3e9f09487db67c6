// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/image_file.h"
#include "method/working_photo.h"
#include "nodes/image/image.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/photometric_stereo.h"

namespace crease {

/// Normals and albedo from three or more photos under known lights, as `crease sfs PHOTOS
/// --lights FILE` makes them: what the command does between parsing its options and writing its
/// outputs, and what the Python package's crease.photometric_stereo runs.
struct PhotometricRequest {
  std::vector<std::string> photos;       ///< paths, one per light, of one size and channels
  std::vector<PhotometricLight> lights;  ///< one per photo, in their order
  std::string lights_name;               ///< how messages name the lights (their file)
  PhotoReading reading;
  std::optional<BilateralNormalsOptions> denoise;  ///< checked by checked_denoise (the caller's)
};

struct PhotometricResult {
  ImageHeader photo_header;  ///< the first photo's, for the outputs' windows and metadata
  Image normals;             ///< four channels: camera-space xyz, validity
  Image albedo;              ///< three channels, the photos' working colour space
};

/// How many steps photometric_normals reports for `request` (`step` after each photo read, the
/// mask, the solve and the filter).
int photometric_steps(const PhotometricRequest& request);

/// Throws BadInput for fewer than three photos: the check the command makes before it reads
/// anything else, and photometric_normals makes again for its other callers.
void require_photometric_count(std::size_t photos);

/// The normals and albedo. Throws BadInput naming the files for fewer than three photos, a
/// light count that is not the photos', photos of different sizes or channels, a bad mask, and
/// what nodes/normals/photometric_stereo.h refuses (naming the lights, images counted from 1).
PhotometricResult photometric_normals(const PhotometricRequest& request,
                                      const std::function<void(const std::string&)>& step = {});

}  // namespace crease
