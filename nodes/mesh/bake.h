// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "nodes/capture/camera.h"
#include "nodes/image/image_view.h"
#include "nodes/mesh/depth_buffer.h"
#include "nodes/mesh/mesh.h"
#include "nodes/mesh/mesh_shading.h"
#include "nodes/mesh/triangle_raster.h"

namespace crease {

struct BakeOptions {
  /// A surface point counts as seen only where N·V > min_facing (N its shading normal, V the unit
  /// direction from it to the camera's centre): near the silhouette a pixel smears a long strip
  /// of surface and photo-based maps are unreliable. 0.2 drops views more than 78° off the normal.
  double min_facing = 0.2;
  /// The occlusion test's depth tolerance, relative to the point's depth (DepthBuffer::sees).
  double depth_tolerance = 1e-3;
};

/// What baking needs from a mesh and a camera, prepared once: the mesh's shading fields, the
/// camera's depth buffer and the UV layout's rasteriser for `uv_size` × `uv_size` texels.
class BakeScene {
 public:
  /// Throws BadInput, prefixed by `what` (the mesh's file), for a mesh without UVs or with a
  /// fault mesh_problem() finds, and for a UV size below 1; throws BadInput for a camera
  /// validate_camera() rejects.
  BakeScene(const Mesh& mesh, const Camera& camera, int uv_size, const std::string& what);

  const MeshShading& shading() const { return shading_; }
  const DepthBuffer& depth() const { return depth_; }
  const Camera& camera() const { return depth_.camera(); }
  int uv_size() const { return uv_size_; }
  const TriangleRaster& uv_raster() const { return uv_raster_; }

 private:
  MeshShading shading_;
  DepthBuffer depth_;
  int uv_size_;
  TriangleRaster uv_raster_;
};

/// Moves a camera-space vector map into the mesh's UV layout and tangent space.
///
/// `camera_map`: RGBA over the camera's image (pixel coordinates of nodes/capture/camera.h; pixels
/// outside its bounds count as invalid): RGB a vector in image-vector convention (x right, y up,
/// z toward the camera, as normal and difference maps are), A = validity. `dst` (≥ 4 channels,
/// the first four written) over `region`, inside the scene's uv_size × uv_size layout
/// (nodes/mesh/uv_layout.h: texel (i, j), row 0 at the top, centre uv ((i+0.5)/N, 1 − (j+0.5)/N)).
///
/// Per texel: the first fan triangle (in mesh order) whose UV triangle holds the texel's centre
/// gives the 3D point and tangent frame (MeshShading::evaluate); the point must be seen (facing:
/// N·V > min_facing; not occluded: DepthBuffer::sees with depth_tolerance); the map is sampled
/// where the point projects (sample_bilinear, so a sample straddling invalid pixels is soft);
/// the vector goes camera → world (Camera::world_from_image_vector) → tangent
/// (TangentFrame::to_tangent), linearly, keeping its length. RGB = the tangent-space vector
/// (x = +u, y = +v, z = normal), A = coverage × validity × seen, coverage being 1 for a texel
/// whose centre a triangle holds and 0 otherwise. Texels with A = 0 have RGB = 0 (pad them
/// with pad_uv_islands). Each texel depends on nothing else, so the result is the same for any
/// region split and thread count.
void bake_to_uv(const ImageView& dst, const ConstImageView& camera_map, const BakeScene& scene,
                const Rect& region, const BakeOptions& options = {});

/// The inverse, for checking a bake and for showing a UV map as the camera sees it: per camera
/// pixel centre of `region` (inside the camera's image), the surface point the depth buffer sees
/// there (the ray through the centre met with the pixel's triangle), its UV and frame, a
/// bilinear sample of `uv_map` (RGBA, square, bounds (0, 0)–(M, M) for any M; texel convention of
/// nodes/mesh/uv_layout.h) and the vector tangent → world → image vector. A = the sample's weight
/// where the point faces the camera (N·V > min_facing), else 0 with RGB = 0; 0 where no surface
/// is seen.
void bake_to_camera(const ImageView& dst, const ConstImageView& uv_map, const BakeScene& scene,
                    const Rect& region, const BakeOptions& options = {});

}  // namespace crease
