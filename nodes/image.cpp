// SPDX-License-Identifier: Apache-2.0
#include "nodes/image.h"

#include <algorithm>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace crease {
namespace {

constexpr std::size_t kCacheLine = 64;
constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kHugePageMinimum = std::size_t(4) << 20;

float* allocate(std::size_t floats) {
  if (floats == 0) return nullptr;
  const std::size_t bytes = floats * sizeof(float);
  const std::size_t alignment = bytes >= kHugePageMinimum ? kHugePage : kCacheLine;
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = (bytes + alignment - 1) / alignment * alignment;
  void* p = std::aligned_alloc(alignment, rounded);
  if (!p) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
  // Advice only: where the kernel has no huge pages to give, the memory is as before.
  if (alignment == kHugePage) ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return static_cast<float*>(p);
}

}  // namespace

void Image::Free::operator()(float* p) const {
  std::free(p);
}

Image::Image(Rect bounds, int channels, float fill)
    : bounds_(bounds.empty() ? Rect{} : bounds), channels_(channels) {
  if (channels < 1) throw_processing("image: needs at least one channel");
  data_.reset(allocate(size()));
  std::fill_n(data_.get(), size(), fill);
}

Image::Image(const Image& other)
    : bounds_(other.bounds_), channels_(other.channels_), data_(allocate(other.size())) {
  std::copy_n(other.data_.get(), size(), data_.get());
}

Image& Image::operator=(const Image& other) {
  if (this != &other) *this = Image(other);
  return *this;
}

}  // namespace crease
