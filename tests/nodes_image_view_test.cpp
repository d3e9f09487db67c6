// SPDX-License-Identifier: Apache-2.0
// Rect, pixel views (offset bounds, negative row strides, wide pixel strides), Image, and
// copy_channels. Every address is checked against an index computed by hand from the layout.
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include "nodes/error.h"
#include "nodes/image/box_reduce.h"
#include "nodes/image/channel_arithmetic.h"
#include "nodes/image/copy_channels.h"
#include "nodes/image/image.h"
#include "nodes/image/image_view.h"
#include "nodes/image/mask_weight.h"
#include "nodes/image/normal_encoding.h"
#include "nodes/image/parallel.h"
#include "nodes/image/rect.h"
#include "nodes/image/same_bits.h"
#include "tests/expect_error.h"

namespace crease {
namespace {

// A value unique to (x, y, c) for the small coordinates these tests use, exact in float.
float tag(int x, int y, int c) {
  return float(x * 1000 + y * 10 + c) + 0.25f;
}

constexpr float kSentinel = -12345.5f;

using test::error_kind_of;

// ---------------------------------------------------------------------------------------------
// Rect

TEST(Rect, SizeAreaAndEmptiness) {
  constexpr Rect r{-3, 7, 5, 10};
  static_assert(r.width() == 8 && r.height() == 3 && r.area() == 24);
  EXPECT_FALSE(r.empty());
  EXPECT_EQ(Rect::from_size(4, 6), (Rect{0, 0, 4, 6}));

  EXPECT_TRUE((Rect{}).empty());
  EXPECT_TRUE((Rect{2, 2, 2, 9}).empty());  // zero width
  EXPECT_TRUE((Rect{2, 2, 9, 2}).empty());  // zero height
  EXPECT_TRUE((Rect{5, 0, 1, 4}).empty());  // inverted
  EXPECT_EQ((Rect{5, 0, 1, 4}).area(), 0);  // not -16
  EXPECT_EQ((Rect{0, 0, 0, 100}).area(), 0);
  // Area does not overflow int for a large frame.
  EXPECT_EQ((Rect{0, 0, 100000, 100000}).area(), std::int64_t(10000000000));
}

TEST(Rect, ContainsPointIsHalfOpen) {
  const Rect r{-3, 7, 5, 10};
  EXPECT_TRUE(r.contains(-3, 7));
  EXPECT_TRUE(r.contains(4, 9));
  EXPECT_FALSE(r.contains(5, 9));   // x1 is outside
  EXPECT_FALSE(r.contains(4, 10));  // y1 is outside
  EXPECT_FALSE(r.contains(-4, 8));
  EXPECT_FALSE(r.contains(0, 6));
  EXPECT_FALSE((Rect{}).contains(0, 0));
}

TEST(Rect, ContainsRect) {
  const Rect r{-3, 7, 5, 10};
  EXPECT_TRUE(r.contains(r));
  EXPECT_TRUE(r.contains(Rect{-2, 8, 4, 9}));
  EXPECT_FALSE(r.contains(Rect{-4, 8, 4, 9}));   // sticks out left
  EXPECT_FALSE(r.contains(Rect{-2, 8, 6, 9}));   // right
  EXPECT_FALSE(r.contains(Rect{-2, 6, 4, 9}));   // top
  EXPECT_FALSE(r.contains(Rect{-2, 8, 4, 11}));  // bottom
  EXPECT_FALSE(r.contains(Rect{100, 100, 101, 101}));
  // An empty rectangle is inside everything, wherever its coordinates are.
  EXPECT_TRUE(r.contains(Rect{}));
  EXPECT_TRUE(r.contains(Rect{1000, 1000, 1000, 2000}));
  EXPECT_TRUE((Rect{}).contains(Rect{50, 50, 40, 60}));
  // ...but an empty rectangle contains no non-empty one.
  EXPECT_FALSE((Rect{}).contains(Rect{0, 0, 1, 1}));
}

TEST(Rect, Intersect) {
  const Rect a{-3, 7, 5, 10}, b{0, 0, 10, 8};
  EXPECT_EQ(intersect(a, b), (Rect{0, 7, 5, 8}));
  EXPECT_EQ(intersect(b, a), intersect(a, b));
  EXPECT_EQ(intersect(a, a), a);
  EXPECT_EQ(intersect(a, Rect{-10, -10, 100, 100}), a);
  // Disjoint and edge-touching rectangles give the canonical empty Rect{}, not inverted leftovers.
  EXPECT_EQ(intersect(a, Rect{20, 20, 30, 30}), Rect{});
  EXPECT_EQ(intersect(a, Rect{5, 7, 9, 10}), Rect{});  // shares only the edge x = 5
  EXPECT_EQ(intersect(a, Rect{-3, 10, 5, 12}), Rect{});
  EXPECT_EQ(intersect(a, Rect{}), Rect{});
  EXPECT_EQ(intersect(Rect{2, 2, 1, 1}, Rect{0, 0, 10, 10}), Rect{});
}

TEST(Rect, Padded) {
  EXPECT_EQ((Rect{1, 2, 3, 4}).padded(2), (Rect{-1, 0, 5, 6}));
  EXPECT_EQ((Rect{0, 0, 10, 6}).padded(-2), (Rect{2, 2, 8, 4}));
  EXPECT_TRUE((Rect{0, 0, 10, 4}).padded(-2).empty());
}

// ---------------------------------------------------------------------------------------------
// Views

TEST(ImageView, TightViewWithOffsetBounds) {
  const Rect bounds{-3, 7, 2, 11};  // 5 x 4, data window starting at (-3, 7)
  const int channels = 3;
  std::vector<float> buffer(std::size_t(bounds.area()) * channels);
  ImageView v(buffer.data(), bounds, channels);
  EXPECT_EQ(v.bounds(), bounds);
  EXPECT_EQ(v.channels(), 3);
  EXPECT_EQ(v.pixel_stride(), std::ptrdiff_t(3 * sizeof(float)));
  EXPECT_EQ(v.row_stride(), std::ptrdiff_t(5 * 3 * sizeof(float)));
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) {
      std::size_t index = (std::size_t(y - 7) * 5 + std::size_t(x + 3)) * 3;
      EXPECT_EQ(v.pixel(x, y), buffer.data() + index) << x << "," << y;
    }
  EXPECT_EQ(v.pixel(-3, 7), buffer.data());
  EXPECT_EQ(v.pixel(1, 10), buffer.data() + buffer.size() - 3);
}

// An OpenFX host hands over rows bottom-up in memory: the view's origin (its top row) is the
// last row in memory and row_stride is -rowBytes. Rows here are padded, as hosts may do.
struct BottomUpBuffer {
  Rect bounds;
  int channels;
  std::size_t row_floats;  // floats per memory row, padding included
  std::vector<float> memory;

  BottomUpBuffer(Rect b, int c, std::size_t padding_floats)
      : bounds(b),
        channels(c),
        row_floats(std::size_t(b.width()) * std::size_t(c) + padding_floats),
        memory(row_floats * std::size_t(b.height()), kSentinel) {}
  std::ptrdiff_t row_bytes() const { return std::ptrdiff_t(row_floats * sizeof(float)); }
  // Memory row 0 holds the bottom image row (y = y1 - 1).
  std::size_t index(int x, int y, int c) const {
    std::size_t memory_row = std::size_t(bounds.y1 - 1 - y);
    return memory_row * row_floats + std::size_t(x - bounds.x0) * std::size_t(channels) +
           std::size_t(c);
  }
  float* origin() { return memory.data() + index(bounds.x0, bounds.y0, 0); }
  ImageView view() {
    return {origin(), bounds, channels, -row_bytes(), std::ptrdiff_t(channels * sizeof(float))};
  }
};

TEST(ImageView, NegativeRowStrideAddressesRowsBottomUp) {
  BottomUpBuffer host(Rect{-2, -5, 4, 3}, 4, 3);  // 6 x 8 RGBA, 3 floats of padding per row
  ImageView v = host.view();
  EXPECT_EQ(v.row_stride(), -std::ptrdiff_t((6 * 4 + 3) * sizeof(float)));
  // Top-left pixel (-2, -5) is the first pixel of the LAST memory row.
  EXPECT_EQ(v.pixel(-2, -5), host.memory.data() + 7 * host.row_floats);
  // Bottom-left (-2, 2) is the very start of memory.
  EXPECT_EQ(v.pixel(-2, 2), host.memory.data());
  // Bottom-right pixel (3, 2): first memory row, sixth pixel.
  EXPECT_EQ(v.pixel(3, 2), host.memory.data() + 5 * 4);
  for (int y = -5; y < 3; ++y)
    for (int x = -2; x < 4; ++x)
      EXPECT_EQ(v.pixel(x, y), host.memory.data() + host.index(x, y, 0)) << x << "," << y;
  // Byte distance between vertically adjacent pixels is exactly -rowBytes.
  auto* a = reinterpret_cast<const std::byte*>(v.pixel(0, 0));
  auto* b = reinterpret_cast<const std::byte*>(v.pixel(0, 1));
  EXPECT_EQ(b - a, -host.row_bytes());
}

TEST(ImageView, ChannelRangeIsRgbOfRgba) {
  const Rect bounds{10, 20, 14, 23};
  std::vector<float> rgba(std::size_t(bounds.area()) * 4);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x)
      for (int c = 0; c < 4; ++c)
        rgba[(std::size_t(y - 20) * 4 + std::size_t(x - 10)) * 4 + std::size_t(c)] = tag(x, y, c);
  ImageView full(rgba.data(), bounds, 4);

  ImageView rgb = full.channel_range(0, 3);
  EXPECT_EQ(rgb.channels(), 3);
  EXPECT_EQ(rgb.pixel_stride(), std::ptrdiff_t(4 * sizeof(float)));  // wider than 3 channels
  EXPECT_EQ(rgb.row_stride(), full.row_stride());
  EXPECT_EQ(rgb.bounds(), bounds);
  ImageView ga = full.channel_range(1, 3);  // G, B, A
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) {
      EXPECT_EQ(rgb.pixel(x, y), full.pixel(x, y));
      EXPECT_EQ(ga.pixel(x, y), full.pixel(x, y) + 1);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(rgb.pixel(x, y)[c], tag(x, y, c));
        EXPECT_EQ(ga.pixel(x, y)[c], tag(x, y, c + 1));
      }
    }
  ImageView alpha = full.channel_range(3, 1);
  EXPECT_EQ(alpha.pixel(13, 22)[0], tag(13, 22, 3));

  EXPECT_EQ(error_kind_of([&] { (void)full.channel_range(2, 3); }), ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] { (void)full.channel_range(-1, 2); }), ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] { (void)full.channel_range(0, 0); }), ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] { (void)full.channel_range(4, 1); }), ErrorKind::Processing);
}

TEST(ImageView, ChannelRangeOfNegativeStrideView) {
  BottomUpBuffer host(Rect{0, 0, 5, 4}, 4, 0);
  ImageView v = host.view();
  ImageView gb = v.channel_range(1, 2);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(gb.pixel(x, y), host.memory.data() + host.index(x, y, 1));
}

TEST(ImageView, CroppedSharesMemory) {
  const Rect bounds{-3, 7, 5, 12};
  std::vector<float> buffer(std::size_t(bounds.area()) * 2);
  ImageView v(buffer.data(), bounds, 2);

  ImageView c = v.cropped(Rect{-1, 8, 3, 10});
  EXPECT_EQ(c.bounds(), (Rect{-1, 8, 3, 10}));
  EXPECT_EQ(c.row_stride(), v.row_stride());
  EXPECT_EQ(c.pixel_stride(), v.pixel_stride());
  for (int y = 8; y < 10; ++y)
    for (int x = -1; x < 3; ++x) EXPECT_EQ(c.pixel(x, y), v.pixel(x, y));

  // Partly outside: the intersection.
  ImageView part = v.cropped(Rect{2, 0, 100, 9});
  EXPECT_EQ(part.bounds(), (Rect{2, 7, 5, 9}));
  EXPECT_EQ(part.pixel(2, 7), buffer.data() + (0 * 8 + 5) * 2);
  EXPECT_EQ(part.pixel(4, 8), buffer.data() + (1 * 8 + 7) * 2);

  // Disjoint: empty.
  EXPECT_TRUE(v.cropped(Rect{50, 50, 60, 60}).empty());

  // Cropping a bottom-up view keeps addressing exact.
  BottomUpBuffer host(Rect{0, -4, 6, 4}, 3, 1);
  ImageView h = host.view().cropped(Rect{1, -1, 4, 2});
  EXPECT_EQ(h.row_stride(), -host.row_bytes());
  for (int y = -1; y < 2; ++y)
    for (int x = 1; x < 4; ++x) EXPECT_EQ(h.pixel(x, y), host.memory.data() + host.index(x, y, 0));
}

TEST(ImageView, ConstConversionKeepsLayout) {
  BottomUpBuffer host(Rect{-1, -1, 3, 2}, 2, 2);
  ImageView v = host.view();
  ConstImageView cv = v;
  EXPECT_EQ(cv.bounds(), v.bounds());
  EXPECT_EQ(cv.channels(), v.channels());
  EXPECT_EQ(cv.row_stride(), v.row_stride());
  EXPECT_EQ(cv.pixel_stride(), v.pixel_stride());
  EXPECT_EQ(cv.pixel(2, 1), v.pixel(2, 1));
}

TEST(ImageView, RejectsNoChannelsOrNoMemory) {
  float f = 0;
  EXPECT_EQ(error_kind_of([&] {
              (void)ImageView(&f, Rect{0, 0, 1, 1}, 0);
            }),
            ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] {
              (void)ImageView(nullptr, Rect{0, 0, 1, 1}, 1);
            }),
            ErrorKind::Processing);
  // An empty view needs no memory.
  EXPECT_NO_THROW((void)ImageView(nullptr, Rect{}, 3));
}

// ---------------------------------------------------------------------------------------------
// Image

TEST(Image, FillAndAt) {
  const Rect bounds{-3, 7, 2, 10};
  Image image(bounds, 3, 0.75f);
  EXPECT_EQ(image.bounds(), bounds);
  EXPECT_EQ(image.channels(), 3);
  EXPECT_FALSE(image.empty());
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(image.at(x, y, c), 0.75f);
  // Tightly packed, top row first, channels interleaved.
  image.at(1, 8, 2) = 9.0f;
  EXPECT_EQ(image.data()[(1 * 5 + 4) * 3 + 2], 9.0f);
  EXPECT_EQ(&image.at(-3, 7, 0), image.data());
  EXPECT_EQ(image.pixel(0, 9), image.data() + (2 * 5 + 3) * 3);
  const Image& const_image = image;
  EXPECT_EQ(const_image.at(1, 8, 2), 9.0f);
  ConstImageView v = const_image.view();
  EXPECT_EQ(v.pixel(1, 8)[2], 9.0f);
  EXPECT_EQ(v.row_stride(), std::ptrdiff_t(5 * 3 * sizeof(float)));

  // Default fill is zero.
  Image zeros(Rect{0, 0, 2, 2}, 1);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(zeros.data()[i], 0.0f);
}

TEST(Image, EmptyBoundsAndBadChannels) {
  Image inverted(Rect{5, 5, 2, 9}, 2);
  EXPECT_TRUE(inverted.empty());
  EXPECT_EQ(inverted.bounds(), Rect{});
  EXPECT_TRUE(inverted.view().empty());
  EXPECT_TRUE(Image().empty());
  EXPECT_EQ(error_kind_of([] { (void)Image(Rect{0, 0, 2, 2}, 0); }), ErrorKind::Processing);
}

TEST(Image, SameBitsComparesBoundsChannelsAndEveryBit) {
  const Image a(Rect{1, 2, 4, 5}, 2, 0.5f);
  Image b = a;
  EXPECT_TRUE(same_bits(a, b));
  b.at(3, 4, 1) = -0.0f;  // differs from +0 in its sign bit only
  Image c = a;
  c.at(3, 4, 1) = 0.0f;
  EXPECT_FALSE(same_bits(b, c));
  b.at(3, 4, 1) = std::nanf("");
  c.at(3, 4, 1) = std::nanf("");
  EXPECT_TRUE(same_bits(b, c));  // the same NaN's bits, though NaN != NaN
  EXPECT_FALSE(same_bits(a, Image(Rect{0, 2, 3, 5}, 2, 0.5f)));  // same size, moved
  EXPECT_FALSE(same_bits(a, Image(Rect{1, 2, 4, 5}, 1, 0.5f)));
  // Empty images have no pixels (a null data()): equal to each other, unequal to any other.
  EXPECT_TRUE(same_bits(Image(), Image()));
  EXPECT_TRUE(same_bits(Image(), Image(Rect{5, 5, 2, 9}, 3)));
  EXPECT_FALSE(same_bits(Image(), a));
  EXPECT_FALSE(same_bits(a, Image()));
}

TEST(Image, MoreThanTheMachinesMemoryIsBadInputGivingTheSize) {
  // 2^20 × 2^20 pixels of 64 channels: 256 TiB, more than any machine this runs on has. No
  // retry can make it fit, so it is not the transient out-of-memory, and nothing is allocated.
  std::string message;
  EXPECT_EQ(error_kind_of([] { (void)Image(Rect::from_size(1 << 20, 1 << 20), 64); }, &message),
            ErrorKind::BadInput);
  EXPECT_NE(message.find("1048576×1048576"), std::string::npos) << message;
  EXPECT_NE(message.find("64 channels"), std::string::npos) << message;
  EXPECT_NE(message.find("262144.0 GiB"), std::string::npos) << message;
  EXPECT_NE(message.find("this machine's"), std::string::npos) << message;
}

// GCC says __SANITIZE_ADDRESS__; clang 14 only __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CREASE_TEST_ADDRESS_SANITIZER
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define CREASE_TEST_ADDRESS_SANITIZER
#endif

TEST(Image, AFailedAllocationWithinTheMachinesMemoryIsTransient) {
#if defined(CREASE_TEST_ADDRESS_SANITIZER)
  GTEST_SKIP() << "AddressSanitizer reserves address space of its own; a limit on it aborts";
#else
  // An address-space limit makes a 4 GiB image fail to allocate although the machine could hold
  // it: a passing condition (other processes, a smaller limit), so Transient, and OutOfMemory,
  // which the OpenFX bundle reports to the host as kOfxStatErrMemory.
  if (double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE)) < 8.0 * (1 << 30))
    GTEST_SKIP() << "needs a machine with 8 GiB of memory or more";
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_AS, &old), 0);
  rlimit tight = old;
  tight.rlim_cur = rlim_t(2) << 30;  // 2 GiB: far above what the test process maps
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &tight), 0);
  std::string message;
  const ErrorKind kind =
      error_kind_of([] { (void)Image(Rect::from_size(1 << 15, 1 << 13), 4); }, &message);
  bool typed = false;
  try {
    (void)Image(Rect::from_size(1 << 15, 1 << 13), 4);
  } catch (const OutOfMemory&) {
    typed = true;
  }
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &old), 0);
  EXPECT_EQ(kind, ErrorKind::Transient) << message;
  EXPECT_NE(message.find("32768×8192"), std::string::npos) << message;
  EXPECT_TRUE(typed);
#endif
}

// ---------------------------------------------------------------------------------------------
// copy_channels

Image tagged(const Rect& bounds, int channels) {
  Image image(bounds, channels);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x)
      for (int c = 0; c < channels; ++c) image.at(x, y, c) = tag(x, y, c);
  return image;
}

TEST(CopyChannels, Identity) {
  const Rect bounds{-3, 7, 6, 12};
  Image src = tagged(bounds, 3);
  Image dst(bounds, 3, kSentinel);
  copy_channels(dst, src, bounds);
  EXPECT_EQ(std::memcmp(dst.data(), src.data(), std::size_t(bounds.area()) * 3 * sizeof(float)), 0);
}

TEST(CopyChannels, ReorderAndFill) {
  const Rect bounds{0, 0, 4, 3};
  Image src = tagged(bounds, 4);
  Image dst(bounds, 5, kSentinel);
  CopyChannelsOptions options;
  options.source_channel = {2, 0, -1, 3, 2};  // B, R, fill, A, B again
  options.fill = 0.5f;
  copy_channels(dst, src, bounds, options);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      EXPECT_EQ(dst.at(x, y, 0), tag(x, y, 2));
      EXPECT_EQ(dst.at(x, y, 1), tag(x, y, 0));
      EXPECT_EQ(dst.at(x, y, 2), 0.5f);
      EXPECT_EQ(dst.at(x, y, 3), tag(x, y, 3));
      EXPECT_EQ(dst.at(x, y, 4), tag(x, y, 2));
    }
}

TEST(CopyChannels, RgbToRgbaPadding) {
  const Rect bounds{2, -2, 7, 3};
  Image rgb = tagged(bounds, 3);

  // Explicit map: alpha filled with 1.
  Image rgba(bounds, 4, kSentinel);
  copy_channels(rgba, rgb, bounds, {{0, 1, 2, -1}, 1.0f});
  // Default map: channel c from channel c, the missing one from `fill` (0).
  Image rgba0(bounds, 4, kSentinel);
  copy_channels(rgba0, rgb, bounds);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(rgba.at(x, y, c), tag(x, y, c));
        EXPECT_EQ(rgba0.at(x, y, c), tag(x, y, c));
      }
      EXPECT_EQ(rgba.at(x, y, 3), 1.0f);
      EXPECT_EQ(rgba0.at(x, y, 3), 0.0f);
    }

  // RGBA to RGB through the default map drops alpha.
  Image back(bounds, 3, kSentinel);
  copy_channels(back, rgba, bounds);
  EXPECT_EQ(std::memcmp(back.data(), rgb.data(), std::size_t(bounds.area()) * 3 * sizeof(float)),
            0);
}

TEST(CopyChannels, FromBottomUpHostViewToImage) {
  BottomUpBuffer host(Rect{-2, -5, 4, 3}, 4, 3);
  for (int y = -5; y < 3; ++y)
    for (int x = -2; x < 4; ++x)
      for (int c = 0; c < 4; ++c) host.memory[host.index(x, y, c)] = tag(x, y, c);
  Image dst(host.bounds, 4, kSentinel);
  copy_channels(dst, host.view(), host.bounds);
  for (int y = -5; y < 3; ++y)
    for (int x = -2; x < 4; ++x)
      for (int c = 0; c < 4; ++c) ASSERT_EQ(dst.at(x, y, c), tag(x, y, c)) << x << "," << y;
  // Row -5 of the image is the last memory row: spot-check the raw memory too.
  EXPECT_EQ(dst.data()[0], host.memory[7 * host.row_floats]);
}

TEST(CopyChannels, FromImageIntoBottomUpHostViewLeavesPaddingAlone) {
  BottomUpBuffer host(Rect{-2, -5, 4, 3}, 4, 3);
  Image src = tagged(host.bounds, 3);
  // RGB image into the RGB of the host's RGBA: alpha and row padding must stay untouched.
  copy_channels(host.view().channel_range(0, 3), src, host.bounds);
  for (std::size_t row = 0; row < 8; ++row) {
    int y = 2 - int(row);  // memory row 0 is y = 2
    for (int x = -2; x < 4; ++x) {
      std::size_t i = row * host.row_floats + std::size_t(x + 2) * 4;
      EXPECT_EQ(host.memory[i + 0], tag(x, y, 0));
      EXPECT_EQ(host.memory[i + 1], tag(x, y, 1));
      EXPECT_EQ(host.memory[i + 2], tag(x, y, 2));
      EXPECT_EQ(host.memory[i + 3], kSentinel);
    }
    for (std::size_t p = 24; p < host.row_floats; ++p)
      EXPECT_EQ(host.memory[row * host.row_floats + p], kSentinel);
  }
}

TEST(CopyChannels, RegionSmallerThanImagesTouchesOnlyTheRegion) {
  const Rect src_bounds{-10, -10, 20, 20}, dst_bounds{0, 0, 16, 12}, region{3, 2, 9, 7};
  Image src = tagged(src_bounds, 2);
  Image dst(dst_bounds, 2, kSentinel);
  copy_channels(dst, src, region);
  for (int y = dst_bounds.y0; y < dst_bounds.y1; ++y)
    for (int x = dst_bounds.x0; x < dst_bounds.x1; ++x)
      for (int c = 0; c < 2; ++c)
        EXPECT_EQ(dst.at(x, y, c), region.contains(x, y) ? tag(x, y, c) : kSentinel)
            << x << "," << y << "," << c;

  // An empty region copies nothing and needs no coverage.
  Image untouched(dst_bounds, 2, kSentinel);
  copy_channels(untouched, src, Rect{100, 100, 100, 200});
  for (int i = 0; i < 16 * 12 * 2; ++i) ASSERT_EQ(untouched.data()[i], kSentinel);
}

TEST(CopyChannels, Errors) {
  const Rect bounds{0, 0, 8, 8};
  Image src = tagged(bounds, 3);
  Image dst(bounds, 3, kSentinel);
  // Destination does not cover the region.
  EXPECT_EQ(error_kind_of([&] {
              copy_channels(dst, src, Rect{4, 4, 9, 8});
            }),
            ErrorKind::Processing);
  // Source does not cover the region.
  Image small_src = tagged(Rect{1, 1, 8, 8}, 3);
  EXPECT_EQ(error_kind_of([&] { copy_channels(dst, small_src, bounds); }), ErrorKind::Processing);
  // The map names a channel the source lacks, or a negative other than -1.
  EXPECT_EQ(error_kind_of([&] {
              copy_channels(dst, src, bounds, {{0, 1, 3}, 0.0f});
            }),
            ErrorKind::Processing);
  EXPECT_EQ(error_kind_of([&] {
              copy_channels(dst, src, bounds, {{0, -2, 1}, 0.0f});
            }),
            ErrorKind::Processing);
  // The map has the wrong number of entries.
  EXPECT_EQ(error_kind_of([&] {
              copy_channels(dst, src, bounds, {{0, 1}, 0.0f});
            }),
            ErrorKind::Processing);
  // No failed call wrote anything.
  for (int i = 0; i < 8 * 8 * 3; ++i) ASSERT_EQ(dst.data()[i], kSentinel);

  // The message says what does not cover what.
  try {
    copy_channels(dst, small_src, bounds);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("source"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// parallel_rows and determinism

TEST(ParallelRows, EveryRowExactlyOnce) {
  const Rect region{-7, -300, 5, 1700};
  std::vector<std::atomic<int>> seen(std::size_t(region.height()));
  for (auto& s : seen) s = 0;
  std::atomic<int> calls{0};
  parallel_rows(region, [&](int y0, int y1) {
    ++calls;
    EXPECT_LT(y0, y1);
    EXPECT_GE(y0, region.y0);
    EXPECT_LE(y1, region.y1);
    for (int y = y0; y < y1; ++y) ++seen[std::size_t(y - region.y0)];
  });
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i].load(), 1) << "row " << i;
  EXPECT_GE(calls.load(), 1);

  int empty_calls = 0;
  parallel_rows(Rect{0, 0, 0, 10}, [&](int, int) { ++empty_calls; });
  parallel_rows(Rect{}, [&](int, int) { ++empty_calls; });
  EXPECT_EQ(empty_calls, 0);
}

// A large source whose values vary in every bit, seen bottom-up with a wide pixel stride.
struct DeterminismFixture {
  static constexpr Rect kBounds{-37, 11, 1500, 1211};  // 1537 x 1200
  BottomUpBuffer host{kBounds, 5, 7};

  DeterminismFixture() {
    std::uint32_t state = 12345u;
    for (float& f : host.memory) {
      state = state * 1664525u + 1013904223u;  // LCG
      std::uint32_t bits = (state >> 9) | 0x3f800000u;
      std::memcpy(&f, &bits, sizeof f);  // [1, 2), every mantissa bit random
      f -= 1.5f;
    }
  }

  Image run(int threads, int tile) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Image out(kBounds, 4, kSentinel);
    CopyChannelsOptions options{{4, 2, -1, 0}, 0.125f};
    ConstImageView src = host.view().channel_range(0, 5);
    if (tile == 0) {
      copy_channels(out, src, kBounds, options);
    } else {
      for (int y = kBounds.y0; y < kBounds.y1; y += tile)
        for (int x = kBounds.x0; x < kBounds.x1; x += tile)
          copy_channels(out, src, intersect(kBounds, Rect{x, y, x + tile, y + tile}), options);
    }
    return out;
  }
};

TEST(CopyChannels, DeterministicAcrossThreadsAndTiles) {
  DeterminismFixture f;
  const std::size_t bytes = std::size_t(DeterminismFixture::kBounds.area()) * 4 * sizeof(float);
  Image one = f.run(1, 0);
  Image two = f.run(2, 0);
  Image tiled_one = f.run(1, 64);
  Image tiled_two = f.run(2, 100);
  EXPECT_EQ(std::memcmp(one.data(), two.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(one.data(), tiled_one.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(one.data(), tiled_two.data(), bytes), 0);
  // And the result is the right one, not merely the same one.
  for (int y : {11, 500, 1210})
    for (int x : {-37, 0, 1499}) {
      EXPECT_EQ(one.at(x, y, 0), f.host.memory[f.host.index(x, y, 4)]);
      EXPECT_EQ(one.at(x, y, 1), f.host.memory[f.host.index(x, y, 2)]);
      EXPECT_EQ(one.at(x, y, 2), 0.125f);
      EXPECT_EQ(one.at(x, y, 3), f.host.memory[f.host.index(x, y, 0)]);
    }
}

}  // namespace
}  // namespace crease

namespace crease {
namespace {

// A 5×3 image whose pixel (x, y) channel c holds 100·c + 10·y + x − 7 (negative, zero and
// positive values), over a data window that does not start at the origin.
Image numbered(int channels) {
  Image image(Rect{2, 1, 7, 4}, channels);
  for (int y = 1; y < 4; ++y)
    for (int x = 2; x < 7; ++x)
      for (int c = 0; c < channels; ++c) image.at(x, y, c) = float(100 * c + 10 * y + x - 7);
  return image;
}

TEST(ChannelArithmetic, MultiplyAndDivideOneChannelInsideTheRegion) {
  const Image factor = numbered(1);
  Image product = numbered(4), quotient = numbered(4);
  const Rect region{3, 1, 6, 3};
  multiply_channel(product, factor, region, {3});
  divide_channel(quotient, factor, region, {3});
  for (int y = 1; y < 4; ++y)
    for (int x = 2; x < 7; ++x)
      for (int c = 0; c < 4; ++c) {
        const float before = float(100 * c + 10 * y + x - 7), f = float(10 * y + x - 7);
        const bool changed = c == 3 && region.contains(x, y);
        EXPECT_EQ(product.at(x, y, c), changed ? before * f : before) << x << "," << y << "," << c;
        if (changed && f == 0)
          EXPECT_TRUE(std::isinf(quotient.at(x, y, c)));
        else
          EXPECT_EQ(quotient.at(x, y, c), changed ? before / f : before);
      }
  // 0 / 0 is NaN, which nodes read as an unknown pixel.
  Image zero(Rect::from_size(1, 1), 1);
  divide_channel(zero, zero, zero.bounds());
  EXPECT_TRUE(std::isnan(zero.at(0, 0, 0)));
}

TEST(ChannelArithmetic, CountAboveMatchesACountByHand) {
  const Image image = numbered(2);
  for (const float threshold : {-100.0f, -1.0f, 0.0f, 12.5f, 1000.0f})
    for (const int channel : {0, 1}) {
      std::int64_t expected = 0;
      for (int y = 1; y < 4; ++y)
        for (int x = 3; x < 7; ++x) expected += image.at(x, y, channel) > threshold;
      EXPECT_EQ(count_above(image, Rect{3, 1, 7, 4}, threshold, {channel}), expected);
    }
  Image nan(Rect::from_size(2, 1), 1);
  nan.at(0, 0, 0) = std::nanf("");
  nan.at(1, 0, 0) = 1;
  EXPECT_EQ(count_above(nan, nan.bounds(), 0.5f), 1);
}

TEST(ChannelArithmetic, SameCountAtAnyThreadCount) {
  Image big(Rect::from_size(301, 257), 1);
  for (int y = 0; y < 257; ++y)
    for (int x = 0; x < 301; ++x) big.at(x, y, 0) = float((x * 7 + y * 13) % 17);
  const std::int64_t many = count_above(big, big.bounds(), 8.0f);
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(count_above(big, big.bounds(), 8.0f), many);
}

TEST(ChannelArithmetic, BadChannelsAndCoverageThrow) {
  Image image = numbered(2);
  EXPECT_EQ(test::error_kind_of([&] { multiply_channel(image, image, image.bounds(), {2}); }),
            ErrorKind::Processing);
  EXPECT_EQ(test::error_kind_of([&] { count_above(image, image.bounds(), 0, {-1}); }),
            ErrorKind::Processing);
  EXPECT_EQ(test::error_kind_of([&] {
              divide_channel(image, image, Rect{0, 0, 3, 3});
            }),
            ErrorKind::Processing);
}

}  // namespace
}  // namespace crease

namespace crease {
namespace {

TEST(NormalEncoding, DecodesAndEncodesAsWrittenByHand) {
  // A DirectX-style packed map: x in B, −y in R, z in G, 0–1 packed.
  const NormalEncoding dx{{2, 0, 1}, {1, -1, 1}, true};
  const float n[3] = {0.36f, -0.48f, 0.8f};  // unit
  Image stored(Rect::from_size(1, 1), 3);
  stored.at(0, 0, 2) = n[0] * 0.5f + 0.5f;
  stored.at(0, 0, 0) = -n[1] * 0.5f + 0.5f;
  stored.at(0, 0, 1) = n[2] * 0.5f + 0.5f;
  Image decoded(stored.bounds(), 4);
  decode_normals(decoded, stored, stored.bounds(), dx);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(decoded.at(0, 0, c), n[c], 1e-6f) << c;
  EXPECT_EQ(decoded.at(0, 0, 3), 1.0f) << "an RGB map is valid everywhere";
  Image encoded = decoded;
  encode_normals(encoded, encoded.bounds(), dx);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(encoded.at(0, 0, c), stored.at(0, 0, c), 1e-6f) << c;
  EXPECT_TRUE(NormalEncoding{}.is_native());
  EXPECT_FALSE(dx.is_native());
}

TEST(NormalEncoding, PackedNormalsAreRenormalisedAndAlphaKept) {
  Image stored(Rect::from_size(2, 1), 4);
  const float q[3] = {0.9f, 0.5f, 0.5f};  // (0.8, 0, 0): too short, as quantisation leaves it
  for (int c = 0; c < 3; ++c) stored.at(0, 0, c) = q[c];
  stored.at(0, 0, 3) = 0.25f;
  for (int c = 0; c < 3; ++c) stored.at(1, 0, c) = 0.5f;  // the zero vector stays zero
  Image decoded(stored.bounds(), 4);
  decode_normals(decoded, stored, stored.bounds(), {{0, 1, 2}, {1, 1, 1}, true});
  EXPECT_FLOAT_EQ(decoded.at(0, 0, 0), 1.0f);
  EXPECT_EQ(decoded.at(0, 0, 3), 0.25f);
  EXPECT_EQ(decoded.at(1, 0, 0), 0.0f);
  EXPECT_EQ(test::error_kind_of([&] {
              decode_normals(decoded, stored, stored.bounds(), {{0, 0, 2}, {1, 1, 1}, false});
            }),
            ErrorKind::Processing);
}

TEST(BoxReduce, MeansOfBlocksWithARowOffsetAndEdges) {
  // src(x, y) = x + 10 y on 5 × 5; blocks of 2 starting at row 1.
  Image src(Rect::from_size(5, 5), 4);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 4; ++c) src.at(x, y, c) = float(x + 10 * y + c);
  Image dst(Rect::from_size(3, 2), 4);
  box_reduce(dst, src, dst.bounds(), {2, 1});
  // Output (0, 0): rows 1-2, columns 0-1: mean of 10, 11, 20, 21 = 15.5.
  EXPECT_FLOAT_EQ(dst.at(0, 0, 0), 15.5f);
  EXPECT_FLOAT_EQ(dst.at(1, 1, 3), (32 + 33 + 42 + 43 + 4 * 3) / 4.0f);
  // Output (2, 1): columns 4-5 (5 is outside), rows 3-4: (34 + 44) / 4, darkened as a proxy is.
  EXPECT_FLOAT_EQ(dst.at(2, 1, 0), (34 + 44) / 4.0f);
  Image same(src.bounds(), 4);
  box_reduce(same, src, src.bounds(), {1, 0});
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(same.at(x, y, 2), src.at(x, y, 2));
}

TEST(MaskWeight, MixTimesClampedMaskAndZeroBeyondIt) {
  Image mask(Rect{1, 0, 3, 1}, 1);
  mask.at(1, 0, 0) = 2.0f;
  mask.at(2, 0, 0) = 0.25f;
  Image weight(Rect::from_size(4, 1), 1);
  mask_weight(weight, mask, weight.bounds(), {0.5f});
  const float expected[4] = {0.0f, 0.5f, 0.125f, 0.0f};
  for (int x = 0; x < 4; ++x) EXPECT_EQ(weight.at(x, 0, 0), expected[x]) << x;
  mask_weight(weight, ConstImageView(), weight.bounds(), {0.75f});
  for (int x = 0; x < 4; ++x) EXPECT_EQ(weight.at(x, 0, 0), 0.75f);
}

}  // namespace
}  // namespace crease
