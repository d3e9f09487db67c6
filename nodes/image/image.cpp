// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/image.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include <fmt/format.h>

#include "nodes/error.h"

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace crease {
namespace {

constexpr std::size_t kCacheLine = 64;
constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kHugePageMinimum = std::size_t(4) << 20;

std::size_t physical_memory() {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return std::size_t(pages) * std::size_t(page);
#endif
  return SIZE_MAX;
}

float* allocate(const Rect& bounds, int channels) {
  const std::size_t floats = std::size_t(bounds.area()) * std::size_t(channels);
  if (floats == 0) return nullptr;
  const std::size_t bytes = floats * sizeof(float);
  static const std::size_t memory = physical_memory();
  if (bytes > memory)
    throw_bad_input(fmt::format(
        "a {}×{} image of {} channels needs {:.1f} GiB, more than this machine's {:.1f} GiB of "
        "memory",
        bounds.width(), bounds.height(), channels, double(bytes) / (1 << 30),
        double(memory) / (1 << 30)));
  const std::size_t alignment = bytes >= kHugePageMinimum ? kHugePage : kCacheLine;
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = (bytes + alignment - 1) / alignment * alignment;
  void* p = std::aligned_alloc(alignment, rounded);
  if (!p)
    throw OutOfMemory(fmt::format("out of memory for a {}×{} image of {} channels ({:.1f} GiB)",
                                  bounds.width(), bounds.height(), channels,
                                  double(bytes) / (1 << 30)));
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

Image::Image(Rect bounds, int channels, NoFill)
    : bounds_(bounds.empty() ? Rect{} : bounds), channels_(channels) {
  if (channels < 1) throw_processing("image: needs at least one channel");
  data_.reset(allocate(bounds_, channels_));
}

Image::Image(Rect bounds, int channels, float fill) : Image(bounds, channels, NoFill{}) {
  std::fill_n(data_.get(), size(), fill);
}

Image Image::uninitialized(Rect bounds, int channels) {
  return Image(bounds, channels, NoFill{});
}

Image::Image(const Image& other)
    : bounds_(other.bounds_),
      channels_(other.channels_),
      data_(allocate(other.bounds_, other.channels_)) {
  std::copy_n(other.data_.get(), size(), data_.get());
}

Image& Image::operator=(const Image& other) {
  if (this != &other) *this = Image(other);
  return *this;
}

}  // namespace crease
