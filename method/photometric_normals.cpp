// SPDX-License-Identifier: Apache-2.0
#include "method/photometric_normals.h"

#include <utility>

#include <fmt/format.h>

#include "method/normal_denoise.h"
#include "method/working_photo.h"
#include "nodes/error.h"

namespace crease {

int photometric_steps(const PhotometricRequest& r) {
  return int(r.photos.size()) + 1 + !r.reading.mask.empty() + r.denoise.has_value();
}

void require_photometric_count(std::size_t photos) {
  if (photos < 3)
    throw_bad_input(
        fmt::format("sfs: photometric stereo needs at least three images; {} given", photos));
}

PhotometricResult photometric_normals(const PhotometricRequest& r,
                                      const std::function<void(const std::string&)>& step) {
  const auto report = [&](const std::string& what) {
    if (step) step(what);
  };
  const std::size_t n = r.photos.size();
  require_photometric_count(n);
  if (r.lights.size() != n)
    throw_bad_input(fmt::format("{}: {} lights for {} images; give one line per image",
                                r.lights_name, r.lights.size(), n));
  std::vector<ImageFile> photos;
  for (const std::string& path : r.photos) {
    photos.push_back(
        read_working_photo(path, r.reading.colorspace, r.reading.channels, r.reading.saturation));
    const ImageFile& first = photos.front();
    if (photos.back().pixels.bounds() != first.pixels.bounds() ||
        photos.back().pixels.channels() != first.pixels.channels())
      throw_bad_input(
          fmt::format("{}: its size or channels differ from those of {}", path, r.photos.front()));
    report(fmt::format("read {}", path));
  }
  const Rect frame = photos.front().pixels.bounds();
  Image mask;
  if (!r.reading.mask.empty()) {
    mask = read_photo_mask(r.reading.mask, frame, r.photos.front());
    report(fmt::format("read mask {}", r.reading.mask));
  }

  std::vector<ConstImageView> views;
  for (const ImageFile& photo : photos) views.push_back(photo.pixels);
  PhotometricResult result{photos.front().header, Image(frame, 4), Image(frame, 3)};
  try {
    photometric_stereo(result.normals, result.albedo, views, r.lights, mask, frame);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::BadInput) throw;
    throw_bad_input(fmt::format("sfs with lights {} (images counted from 1 in the order given): {}",
                                r.lights_name, e.what()));
  }
  report(fmt::format("photometric stereo, {} images", n));
  if (r.denoise) {
    denoise_normals(result.normals, *r.denoise);
    report(fmt::format("denoise spatial {:g} px, range {:g}°", r.denoise->spatial_sigma,
                       r.denoise->range_sigma_deg));
  }
  return result;
}

}  // namespace crease
