// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image.h"

namespace crease {

/// Normals of the smooth convex-looking surface inflated from a silhouette: the height
/// z = 2·√h, where −Δh = 1 inside the mask and h = 0 outside (a Poisson problem on the pixel
/// grid, solved exactly by sparse Cholesky). A disk of radius R gives h = (R² − r²)/4, so
/// z = √(R² − r²): the sphere; an ellipse gives an ellipsoid. At the silhouette the normals turn
/// perpendicular to the view, along the outline's outward normal (the occluding-contour
/// constraint), and in between they are a plausible guess for a roughly convex object.
///
/// `mask` (channel 0 > 0.5) over `domain`; pixels outside the domain count as outside. The
/// result covers `domain` (4 channels: unit xyz camera space, x right, y up, z toward the camera;
/// A = 1 inside the mask, 0 with xyz = 0 outside). A global solve: every pixel depends on the
/// whole silhouette, so there are no tiles; it is deterministic (one thread, fixed ordering).
Image silhouette_normals(const ConstImageView& mask, const Rect& domain);

}  // namespace crease
