// SPDX-License-Identifier: Apache-2.0
// check_exr_structure against files OpenImageIO writes (scanline, tiled, multi-part: all pass)
// and the same files with one claim rewritten by hand to exceed what the file holds.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "io/exr_structure.h"
#include "io/image_file.h"
#include "nodes/error.h"
#include "tests/expect_error.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::contains;
using test::error_of;
using test::TempDir;

using Bytes = std::string;

void put_int32(Bytes& b, std::size_t at, std::int32_t v) {
  for (int i = 0; i < 4; ++i) b[at + std::size_t(i)] = char((std::uint32_t(v) >> (8 * i)) & 0xff);
}
Bytes int32(std::int32_t v) {
  Bytes b(4, '\0');
  put_int32(b, 0, v);
  return b;
}

// Where the value of attribute `name` of type `type` starts (after its size), or npos.
std::size_t value_of(const Bytes& b, const std::string& name, const std::string& type) {
  const std::string key = name + '\0' + type + '\0';
  const std::size_t at = b.find(key);
  return at == Bytes::npos ? at : at + key.size() + 4;
}

// An RGB half image of w × h written by OpenImageIO (tiled when `tile` > 0), `parts` subimages.
fs::path write_exr(const fs::path& path, int w, int h, const std::string& compression, int tile,
                   int parts = 1) {
  std::vector<OIIO::ImageSpec> specs;
  for (int p = 0; p < parts; ++p) {
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::HALF);
    spec.attribute("compression", compression);
    spec.attribute("oiio:subimagename", "part" + std::to_string(p));
    if (tile > 0) spec.tile_width = spec.tile_height = tile;
    specs.push_back(spec);
  }
  auto out = OIIO::ImageOutput::create(path.string());
  EXPECT_TRUE(out->open(path.string(), int(specs.size()), specs.data())) << out->geterror();
  std::vector<float> pixels(std::size_t(w * h * 3), 0.25f);
  for (int p = 0; p < parts; ++p) {
    if (p > 0) {
      EXPECT_TRUE(
          out->open(path.string(), specs[std::size_t(p)], OIIO::ImageOutput::AppendSubimage));
    }
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << out->geterror();
  }
  out->close();
  return path;
}

void expect_refused(const fs::path& p, const std::vector<std::string>& words) {
  const std::optional<Error> e = error_of([&] { check_exr_structure(p); });
  ASSERT_TRUE(e) << p << " was not refused";
  EXPECT_EQ(e->kind(), ErrorKind::BadInput);
  EXPECT_TRUE(contains(e->what(), p.string())) << e->what();
  for (const auto& w : words) EXPECT_TRUE(contains(e->what(), w)) << w << ": " << e->what();
  // The image reader refuses it with the same message before OpenEXR sees it.
  const std::optional<Error> r = error_of([&] { read_headers(p); });
  ASSERT_TRUE(r);
  EXPECT_EQ(std::string(r->what()), std::string(e->what()));
}

TEST(ExrStructure, FilesOpenImageIOWritesPass) {
  TempDir dir;
  for (const auto& [name, compression, tile, parts] :
       std::vector<std::tuple<std::string, std::string, int, int>>{{"scan_none.exr", "none", 0, 1},
                                                                   {"scan_zip.exr", "zip", 0, 1},
                                                                   {"scan_dwab.exr", "dwab", 0, 1},
                                                                   {"tiled.exr", "piz", 16, 1},
                                                                   {"parts.exr", "zip", 0, 3}}) {
    const fs::path p = write_exr(dir / name, 61, 47, compression, tile, parts);
    EXPECT_NO_THROW(check_exr_structure(p)) << name;
    EXPECT_NO_THROW(read_image(p)) << name;
  }
}

TEST(ExrStructure, FilesThatAreNotExrAreNotLookedAt) {
  TempDir dir;
  test::write_bytes(dir / "a.exr", "this is not an image\n");
  test::write_bytes(dir / "empty.exr", "");
  EXPECT_NO_THROW(check_exr_structure(dir / "a.exr"));
  EXPECT_NO_THROW(check_exr_structure(dir / "empty.exr"));
  EXPECT_NO_THROW(check_exr_structure(dir / "missing.exr"));
}

TEST(ExrStructure, AnAttributeLargerThanTheRestOfTheFileIsRefused) {
  TempDir dir;
  Bytes b = test::read_bytes(write_exr(dir / "ok.exr", 16, 16, "zip", 0));
  const std::size_t at = value_of(b, "channels", "chlist");
  ASSERT_NE(at, Bytes::npos);
  for (std::int32_t size : {2000000000, -5}) {
    put_int32(b, at - 4, size);
    test::write_bytes(dir / "bomb.exr", b);
    expect_refused(dir / "bomb.exr", {"'channels'", "claims " + std::to_string(size) + " bytes"});
  }
}

// OpenEXR reads a channel list up to its empty name and a box2i as 16 bytes, whatever their
// sizes say: a size that disagrees hides the rest of the header from a reader that goes by
// sizes (the fuzzer's file: a channel list 3 bytes short in front of a 100000² dataWindow).
TEST(ExrStructure, AChannelListWhoseSizeDisagreesIsRefused) {
  TempDir dir;
  Bytes b = test::read_bytes(write_exr(dir / "ok.exr", 16, 16, "zip", 0));
  const std::size_t at = value_of(b, "channels", "chlist");
  ASSERT_NE(at, Bytes::npos);
  std::int32_t size;
  std::memcpy(&size, &b[at - 4], 4);
  for (std::int32_t wrong : {size - 3, size + 2}) {
    Bytes c = b;
    put_int32(c, at - 4, wrong);
    test::write_bytes(dir / "short.exr", c);
    expect_refused(dir / "short.exr", {"channel list 'channels' does not end where its size (" +
                                       std::to_string(wrong) + " bytes) says"});
  }
}

TEST(ExrStructure, AFixedSizeValueOfAnotherSizeIsRefused) {
  TempDir dir;
  Bytes b = test::read_bytes(write_exr(dir / "ok.exr", 16, 16, "zip", 0));
  const std::size_t at = value_of(b, "dataWindow", "box2i");
  ASSERT_NE(at, Bytes::npos);
  put_int32(b, at - 4, 12);
  test::write_bytes(dir / "box.exr", b);
  expect_refused(dir / "box.exr", {"'dataWindow' of type box2i has 12 bytes, not 16"});
}

TEST(ExrStructure, AnOffsetTableLargerThanTheFileIsRefused) {
  TempDir dir;
  // 1 × 2²⁸ scanlines uncompressed: 2²⁸ chunks, 2 GiB of offsets, in a file of a few hundred
  // bytes.
  Bytes b = test::read_bytes(write_exr(dir / "scan.exr", 16, 16, "none", 0));
  std::size_t at = value_of(b, "dataWindow", "box2i");
  ASSERT_NE(at, Bytes::npos);
  put_int32(b, at + 12, (1 << 28) - 1);
  test::write_bytes(dir / "tall.exr", b);
  expect_refused(dir / "tall.exr", {"268435456 chunks"});

  // ZIP's 16 lines a chunk: the same window is 2²⁴ chunks.
  b = test::read_bytes(write_exr(dir / "zip.exr", 16, 16, "zip", 0));
  put_int32(b, value_of(b, "dataWindow", "box2i") + 12, (1 << 28) - 1);
  test::write_bytes(dir / "tall_zip.exr", b);
  expect_refused(dir / "tall_zip.exr", {"16777216 chunks"});

  // Tiles of 1 × 1 over 2³¹ × 2³¹ pixels: 2⁶² tiles, whose count overflows no counter.
  b = test::read_bytes(write_exr(dir / "tiled.exr", 32, 32, "zip", 16));
  at = value_of(b, "tiles", "tiledesc");
  ASSERT_NE(at, Bytes::npos);
  put_int32(b, at, 1);
  put_int32(b, at + 4, 1);
  at = value_of(b, "dataWindow", "box2i");
  put_int32(b, at, -(1 << 30));
  put_int32(b, at + 4, -(1 << 30));
  put_int32(b, at + 8, (1 << 30) - 1);
  put_int32(b, at + 12, (1 << 30) - 1);
  test::write_bytes(dir / "tiny_tiles.exr", b);
  expect_refused(dir / "tiny_tiles.exr", {"4611686018427387904 chunks"});

  // A multi-part file's chunkCount.
  b = test::read_bytes(write_exr(dir / "parts.exr", 16, 16, "zip", 0, 2));
  at = value_of(b, "chunkCount", "int");
  ASSERT_NE(at, Bytes::npos);
  put_int32(b, at, 1 << 30);
  test::write_bytes(dir / "parts_bomb.exr", b);
  expect_refused(dir / "parts_bomb.exr", {"chunks"});
}

TEST(ExrStructure, ATileLargerThanItsWindowAndThe4096SquareIsRefused) {
  TempDir dir;
  // Tiles larger than a small image are common and pass, up to 4096 × 4096 pixels.
  const fs::path small = write_exr(dir / "small.exr", 8, 6, "none", 64);
  EXPECT_NO_THROW(check_exr_structure(small));
  const Bytes b = test::read_bytes(write_exr(dir / "tiled.exr", 8, 6, "none", 4));
  const std::size_t at = value_of(b, "tiles", "tiledesc");
  ASSERT_NE(at, Bytes::npos);
  auto with_tiles = [&](const std::string& name, std::int32_t w, std::int32_t h) {
    Bytes edited = b;
    put_int32(edited, at, w);
    put_int32(edited, at + 4, h);
    test::write_bytes(dir / name, edited);
    return dir / name;
  };
  EXPECT_NO_THROW(check_exr_structure(with_tiles("square.exr", 4096, 4096)));
  expect_refused(with_tiles("wider.exr", 4097, 4096),
                 {"tiles of 4097 x 4096 pixels", "8 x 6 data window", "16777216 pixels"});
  // 4 × 2²⁶: OpenImageIO allocated a 3 GiB tile for this 8 × 6 image before finding no tiles.
  expect_refused(with_tiles("tall.exr", 4, 1 << 26), {"tiles of 4 x 67108864 pixels"});
  // Without a data window (its attribute renamed) OpenImageIO read that file the same way.
  Bytes unnamed = test::read_bytes(dir / "tall.exr");
  const std::size_t name = unnamed.find("dataWindow");
  ASSERT_NE(name, Bytes::npos);
  unnamed[name + 9] = 'X';
  test::write_bytes(dir / "unnamed.exr", unnamed);
  expect_refused(dir / "unnamed.exr", {"tiles of 4 x 67108864 pixels", "no data window"});
  unnamed = test::read_bytes(small);
  unnamed[unnamed.find("dataWindow") + 9] = 'X';
  test::write_bytes(dir / "small_unnamed.exr", unnamed);
  EXPECT_NO_THROW(check_exr_structure(dir / "small_unnamed.exr"));
}

// Built by hand: the magic number, version 2, then one attribute.
Bytes one_attribute(const std::string& name, const std::string& type, const Bytes& value) {
  return Bytes("\x76\x2f\x31\x01", 4) + int32(2) + name + '\0' + type + '\0' +
         int32(std::int32_t(value.size())) + value + '\0';
}

TEST(ExrStructure, APreviewClaimingMorePixelsThanItHoldsIsRefused) {
  TempDir dir;
  test::write_bytes(dir / "preview.exr",
                    one_attribute("preview", "preview", int32(65535) + int32(65535)));
  expect_refused(dir / "preview.exr", {"65535×65535 pixels in 8 bytes"});
  // A preview whose pixels are all there passes (and the file then fails in OpenEXR for its
  // missing attributes, not here).
  test::write_bytes(dir / "small.exr",
                    one_attribute("preview", "preview", int32(2) + int32(1) + Bytes(8, '\x7f')));
  EXPECT_NO_THROW(check_exr_structure(dir / "small.exr"));
}

TEST(ExrStructure, OverlongAndUnterminatedNamesAreRefused) {
  TempDir dir;
  test::write_bytes(dir / "long.exr", one_attribute(std::string(40, 'n'), "int", int32(1)));
  expect_refused(dir / "long.exr", {"longer than 31 bytes"});
  test::write_bytes(dir / "cut.exr", Bytes("\x76\x2f\x31\x01", 4) + int32(2) + "channe");
  expect_refused(dir / "cut.exr", {"ends inside an attribute name"});
}

}  // namespace
}  // namespace crease
