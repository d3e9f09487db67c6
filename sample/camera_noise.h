// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image.h"

namespace crease::sample {

/// The camera that takes the sample capture's photos: a raw sensor's noise and quantisation, so
/// that the method's errors on the sample mean what they would on a real camera's photos.
///
/// Noise: Poisson–Gaussian, the photo-electrons' shot noise and the read noise, in the
/// heteroscedastic normal approximation of Foi, Trimeche, Katkovnik & Egiazarian, "Practical
/// Poissonian-Gaussian noise modeling and fitting for single-image raw-data" (IEEE TIP 2008):
/// a linear value v (clipped at 0) collects e = v · full_well / white electrons, and the photo
/// reads (e + √e·g₁ + read_noise·g₂) · white / full_well with g₁, g₂ standard normal, so its
/// variance is v·white/full_well + (read_noise·white/full_well)². With the defaults a skin value
/// of 0.3 has 0.9% noise and a shadow of 0.02 has 3.5%, a full-frame sensor at its base ISO.
/// Quantisation: `bits` 8, 12 or 16 round the value to one of 2^bits codes over [0, white]
/// (clipped there, as a sensor saturates); 0 leaves it a float.
struct CameraNoise {
  double full_well = 40000;  ///< electrons at the white level
  double read_noise = 3;     ///< electrons RMS
  double white = 1.0;        ///< the linear value of the top code
  int bits = 12;             ///< 0, 8, 12 or 16
};

/// Throws bad input naming the field when `noise` is out of range (full_well and white
/// positive and finite, read_noise ≥ 0 and finite, bits one of 0, 8, 12, 16).
void validate_camera_noise(const CameraNoise& noise);

/// `render`'s first three channels as the camera records them: noise from counter-based random
/// numbers keyed by `photo` (each photo's own) and the pixel, so the same every time and at any
/// thread count.
Image photo_of(const Image& render, int photo, const CameraNoise& noise);

}  // namespace crease::sample
