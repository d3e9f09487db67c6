// SPDX-License-Identifier: Apache-2.0
#include "renderer/primary_hits.h"

namespace crease::renderer {

bool PrimaryHits::same(const Key& key) const {
  if (!key_) return false;
  const std::shared_ptr<const SceneGeometry> a = key_->geometry.lock(), b = key.geometry.lock();
  const Camera &c = key_->camera, &d = key.camera;
  return a && a == b && c.width == d.width && c.height == d.height && c.K == d.K && c.R == d.R &&
         c.t == d.t && key_->frame == key.frame && key_->sampler == key.sampler &&
         key_->centred == key.centred && key_->region == key.region && key_->samples == key.samples;
}

bool PrimaryHits::prepare(const Key& key) {
  if (same(key)) return !hits_.empty();
  key_ = key;
  hits_.clear();
  hits_.shrink_to_fit();
  stored_.clear();
  const std::size_t rows = std::size_t(key.region.height()) * std::size_t(key.samples);
  const std::size_t count = rows * std::size_t(key.region.width());
  if (count == 0 || count > max_bytes_ / sizeof(std::optional<Hit>)) return false;
  hits_.resize(count);
  stored_.assign(rows, 0);
  return true;
}

const std::optional<Hit>* PrimaryHits::row(int s, int y) const {
  const std::size_t r =
      std::size_t(s) * std::size_t(key_->region.height()) + std::size_t(y - key_->region.y0);
  return stored_[r] ? hits_.data() + r * std::size_t(key_->region.width()) : nullptr;
}

std::optional<Hit>* PrimaryHits::fill(int s, int y) {
  const std::size_t r =
      std::size_t(s) * std::size_t(key_->region.height()) + std::size_t(y - key_->region.y0);
  return hits_.data() + r * std::size_t(key_->region.width());
}

void PrimaryHits::stored(int s, int y) {
  stored_[std::size_t(s) * std::size_t(key_->region.height()) + std::size_t(y - key_->region.y0)] =
      1;
}

}  // namespace crease::renderer
