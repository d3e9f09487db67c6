// SPDX-License-Identifier: Apache-2.0
// check_png_structure against a PNG that OpenImageIO writes (passes) and the same file with a
// chunk that claims more than the file holds, as a fuzzer found (2.1 GB for a 359-byte file).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "io/png_structure.h"
#include "nodes/error.h"
#include "tests/expect_error.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::expect_bad_input;
using test::TempDir;

using Bytes = std::string;

Bytes big_endian(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 0xff), char((v >> 8) & 0xff), char(v & 0xff)};
}

// A 5×4 RGB PNG as OpenImageIO writes it: signature, IHDR (8 + 13 + 4 bytes), ..., IEND.
fs::path small_png(const TempDir& dir) {
  const fs::path path = dir.path() / "small.png";
  ImageHeader header;
  header.display_window = header.data_window = Rect::from_size(5, 4);
  header.channel_names = {"R", "G", "B"};
  WriteOptions options;
  options.type = PixelType::UInt8;
  AtomicOutput out(path, {});
  write_image(out, Image(header.data_window, 3, 0.5f), header, options);
  return path;
}

constexpr std::size_t kAfterHeader = 8 + 25;  // the signature and IHDR

TEST(PngStructure, APngAsWrittenPasses) {
  TempDir dir;
  const fs::path path = small_png(dir);
  EXPECT_NO_THROW(check_png_structure(path));
  EXPECT_EQ(read_image(path).pixels.bounds(), Rect::from_size(5, 4));
}

TEST(PngStructure, AChunkClaimingMoreThanTheFileHoldsIsRefused) {
  // The fuzzer's file: a tEXt chunk whose length field reads 0x796d0000 (2037186560 bytes).
  TempDir dir;
  const fs::path path = small_png(dir);
  Bytes b = test::read_bytes(path);
  b.insert(kAfterHeader, big_endian(0x796d0000) + "tEXtSoftware");
  test::write_bytes(path, b);
  const std::string at = std::to_string(kAfterHeader);
  expect_bad_input([&] { check_png_structure(path); }, {path.string(), "chunk 'tEXt' at byte " + at,
                                                        "claims 2037186560 bytes", "left"});
  expect_bad_input([&] { read_image(path); }, {path.string(), "tEXt", "claims 2037186560"});
  expect_bad_input([&] { read_headers(path); }, {path.string(), "tEXt", "claims 2037186560"});
}

TEST(PngStructure, ALengthBeyondTheFormatsIsRefused) {
  TempDir dir;
  const fs::path path = small_png(dir);
  Bytes b = test::read_bytes(path);
  b.insert(kAfterHeader, big_endian(0xfffffff0u) + "zTXt");
  test::write_bytes(path, b);
  expect_bad_input([&] { read_image(path); }, {path.string(), "zTXt", "4294967280 bytes",
                                               "more than the format's 2147483647"});
}

TEST(PngStructure, ATruncatedFileIsRefusedAtTheChunkItEndsIn) {
  TempDir dir;
  const fs::path path = small_png(dir);
  Bytes b = test::read_bytes(path);
  const std::size_t idat = b.find("IDAT");
  ASSERT_NE(idat, Bytes::npos);
  test::write_bytes(path, b.substr(0, idat + 6));
  expect_bad_input([&] { read_image(path); },
                   {path.string(), "chunk 'IDAT' at byte " + std::to_string(idat - 4), "left"});
}

TEST(PngStructure, OtherFilesAreNotLookedAt) {
  TempDir dir;
  const fs::path path = dir.path() / "not.png";
  test::write_bytes(path, "GIF89a, not a PNG");
  EXPECT_NO_THROW(check_png_structure(path));
  EXPECT_NO_THROW(check_png_structure(dir.path() / "missing.png"));
}

}  // namespace
}  // namespace crease
