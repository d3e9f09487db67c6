// SPDX-License-Identifier: Apache-2.0
#include "io/exr_structure.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "io/message_value.h"
#include "nodes/error.h"

namespace crease {
namespace {

// The layout, from the OpenEXR file layout document: the magic number 20000630 and a version
// field (2 in its low byte, flags above it), then headers of attributes (name\0 type\0 int32
// size, the value), each header ended by a zero byte, a multi-part file's list of headers by
// one more; then each part's offset table, 8 bytes a chunk.
constexpr std::array<unsigned char, 4> kMagic = {0x76, 0x2f, 0x31, 0x01};
constexpr std::uint32_t kTiledFlag = 0x200, kLongNamesFlag = 0x400, kMultiPartFlag = 0x1000;

// Scanlines per chunk of each compression code (none, RLE, ZIPS, ZIP, PIZ, PXR24, B44, B44A,
// DWAA, DWAB).
constexpr std::array<int, 10> kLinesPerChunk = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};

constexpr std::uintmax_t kMost = std::numeric_limits<std::uintmax_t>::max();

// The value sizes of the attribute types whose values have one size (the OpenEXR file layout's
// predefined types).
const std::map<std::string, std::int32_t> kFixedSizes = {
    {"box2i", 16},    {"box2f", 16},   {"compression", 1},
    {"lineOrder", 1}, {"envmap", 1},   {"deepImageState", 1},
    {"float", 4},     {"double", 8},   {"int", 4},
    {"v2i", 8},       {"v2f", 8},      {"v2d", 16},
    {"v3i", 12},      {"v3f", 12},     {"v3d", 24},
    {"m33f", 36},     {"m33d", 72},    {"m44f", 64},
    {"m44d", 128},    {"tiledesc", 9}, {"rational", 8},
    {"timecode", 8},  {"keycode", 28}, {"chromaticities", 32}};

// a × b and a + b, at most kMost: a 2³² × 2³² window of 1×1 tiles overflows 64 bits.
std::uintmax_t product(std::uintmax_t a, std::uintmax_t b) {
  return b != 0 && a > kMost / b ? kMost : a * b;
}
std::uintmax_t sum(std::uintmax_t a, std::uintmax_t b) {
  return a > kMost - b ? kMost : a + b;
}

struct Part {
  std::optional<std::array<std::int32_t, 4>> data_window;
  std::optional<int> compression;
  std::optional<std::array<std::uint32_t, 2>> tile_size;
  std::optional<std::int32_t> chunk_count;
};

class Reader {
 public:
  Reader(const std::filesystem::path& path, std::ifstream& in, std::uintmax_t size)
      : path_(path), in_(in), size_(size) {}

  std::uintmax_t left() const { return size_ - at_; }
  std::uintmax_t at() const { return at_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw_bad_input(fmt::format("{}: not a valid OpenEXR file: {}", path_.string(), what));
  }

  void read(void* to, std::size_t n, const char* what) {
    if (n > left() || !in_.read(static_cast<char*>(to), std::streamsize(n)))
      fail(fmt::format("the file ends inside {}", what));
    at_ += n;
  }

  void skip(std::uintmax_t n) {
    at_ += n;
    in_.seekg(std::streamoff(at_));
  }

  /// A zero-terminated name of at most `max` bytes; empty at the end of a header.
  std::string name(std::size_t max, const char* what) {
    std::string s;
    for (;;) {
      char c;
      read(&c, 1, what);
      if (c == '\0') return s;
      if (s.size() == max)
        fail(fmt::format("{} {}… is longer than {} bytes", what, quote_for_message(s), max));
      s.push_back(c);
    }
  }

  std::int32_t int32(const char* what) {
    unsigned char b[4];
    read(b, 4, what);
    return std::int32_t(std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
                        std::uint32_t(b[3]) << 24);
  }

 private:
  const std::filesystem::path& path_;
  std::ifstream& in_;
  std::uintmax_t size_;
  std::uintmax_t at_ = 0;
};

// One header's attributes up to its ending zero byte; false when the header is empty (the end
// of a multi-part file's list).
bool read_header(Reader& r, std::size_t max_name, Part& part) {
  for (bool first = true;; first = false) {
    const std::string name = r.name(max_name, "an attribute name");
    if (name.empty()) return !first;
    const std::string type = r.name(max_name, "an attribute type");
    const std::int32_t size = r.int32("an attribute size");
    if (size < 0 || std::uintmax_t(size) > r.left())
      r.fail(fmt::format("attribute {} claims {} bytes and {} are left", quote_for_message(name),
                         size, r.left()));
    const std::uintmax_t value_end = r.at() + std::uintmax_t(size);
    // OpenEXR reads a value of a fixed-size type by its type, not by its size, and a channel
    // list entry by entry up to its empty name: a size that disagrees would put the rest of the
    // header where this check does not look (a fuzzer's file claimed 100000 × 100000 pixels
    // behind a channel list 3 bytes short, and cost 1.9 GB).
    if (const auto fixed = kFixedSizes.find(type);
        fixed != kFixedSizes.end() && size != fixed->second)
      r.fail(fmt::format("attribute {} of type {} has {} bytes, not {}", quote_for_message(name),
                         type, size, fixed->second));
    if (type == "chlist") {
      for (;;) {
        const std::string channel = r.name(255, "a channel name");
        if (channel.empty() || r.at() + 16 > value_end) {
          if (channel.empty() && r.at() == value_end) break;
          r.fail(fmt::format("channel list {} does not end where its size ({} bytes) says",
                             quote_for_message(name), size));
        }
        r.skip(16);
      }
    } else if (name == "dataWindow" && type == "box2i" && size == 16) {
      std::array<std::int32_t, 4> box;
      for (auto& v : box) v = r.int32("dataWindow");
      part.data_window = box;
    } else if (name == "compression" && type == "compression" && size == 1) {
      unsigned char c;
      r.read(&c, 1, "compression");
      part.compression = c;
    } else if (name == "tiles" && type == "tiledesc" && size == 9) {
      part.tile_size = {std::uint32_t(r.int32("tiles")), std::uint32_t(r.int32("tiles"))};
    } else if (name == "chunkCount" && type == "int" && size == 4) {
      part.chunk_count = r.int32("chunkCount");
    } else if (type == "preview") {
      if (size < 8) r.fail(fmt::format("preview {} has {} bytes", quote_for_message(name), size));
      const std::uint32_t w = std::uint32_t(r.int32("a preview")),
                          h = std::uint32_t(r.int32("a preview"));
      if (std::uintmax_t(w) * h * 4 + 8 != std::uintmax_t(size))
        r.fail(fmt::format("preview {} claims {}×{} pixels in {} bytes", quote_for_message(name), w,
                           h, size));
    }
    r.skip(value_end - r.at());
  }
}

// The chunks a part's offset table holds at least (level 0 of a tiled part), or nothing when
// the header lacks what the count needs (OpenEXR then refuses the file itself).
std::optional<std::uintmax_t> min_chunks(const Part& p, bool single_part_tiled) {
  if (p.chunk_count) return std::uintmax_t(std::max<std::int32_t>(*p.chunk_count, 0));
  if (!p.data_window) return std::nullopt;
  const auto& w = *p.data_window;
  const std::int64_t width = std::int64_t(w[2]) - w[0] + 1, height = std::int64_t(w[3]) - w[1] + 1;
  if (width <= 0 || height <= 0) return std::nullopt;
  if (single_part_tiled || p.tile_size) {
    if (!p.tile_size || (*p.tile_size)[0] == 0 || (*p.tile_size)[1] == 0) return std::nullopt;
    const std::uintmax_t tx = (*p.tile_size)[0], ty = (*p.tile_size)[1];
    return product((std::uintmax_t(width) + tx - 1) / tx, (std::uintmax_t(height) + ty - 1) / ty);
  }
  if (!p.compression || *p.compression >= int(kLinesPerChunk.size())) return std::nullopt;
  const std::uintmax_t lines = std::uintmax_t(kLinesPerChunk[std::size_t(*p.compression)]);
  return (std::uintmax_t(height) + lines - 1) / lines;
}

// A reader holds at least one whole tile, converted (OpenImageIO allocates a tile's pixels as
// floats before it reads one), so a tile much larger than its data window costs memory for
// nothing but padding: an 832-byte file with 4 × 2²⁶ tiles over 8 × 6 pixels took `crease
// convert` to 3.2 GB. Tiles up to kMaxPaddingTile pixels (4096 × 4096) pass whatever the
// window, as do tiles no larger than the window (its own size is checked where its pixels are
// allocated); larger tiles in a header without a data window, or with an empty one, do not (a
// fuzzer's copy of that file with its dataWindow attribute renamed was read the same way).
constexpr std::uintmax_t kMaxPaddingTile = std::uintmax_t(1) << 24;

void check_tile_size(const Reader& r, const Part& p) {
  if (!p.tile_size) return;
  const std::uintmax_t tile = product((*p.tile_size)[0], (*p.tile_size)[1]);
  if (tile <= kMaxPaddingTile) return;
  if (!p.data_window)
    r.fail(
        fmt::format("its tiles of {} x {} pixels are larger than {} pixels and it has no data "
                    "window (a reader holds a whole tile)",
                    (*p.tile_size)[0], (*p.tile_size)[1], kMaxPaddingTile));
  const auto& w = *p.data_window;
  const std::int64_t width = std::max<std::int64_t>(0, std::int64_t(w[2]) - w[0] + 1),
                     height = std::max<std::int64_t>(0, std::int64_t(w[3]) - w[1] + 1);
  const std::uintmax_t window = product(std::uintmax_t(width), std::uintmax_t(height));
  if (tile > window)
    r.fail(
        fmt::format("its tiles of {} x {} pixels are larger than its {} x {} data window "
                    "and than {} pixels (a reader holds a whole tile)",
                    (*p.tile_size)[0], (*p.tile_size)[1], width, height, kMaxPaddingTile));
}

}  // namespace

void check_exr_structure(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) return;  // the reader that follows reports it
  std::array<unsigned char, 4> magic{};
  if (!in.read(reinterpret_cast<char*>(magic.data()), 4) || magic != kMagic) return;
  in.seekg(0);
  Reader r(path, in, size);
  r.skip(4);
  const std::uint32_t version = std::uint32_t(r.int32("the version field"));
  const std::size_t max_name = (version & kLongNamesFlag) ? 255 : 31;
  const bool multi_part = version & kMultiPartFlag;
  std::uintmax_t chunks = 0;
  for (;;) {
    Part part;
    if (!read_header(r, max_name, part)) break;
    check_tile_size(r, part);
    if (const auto n = min_chunks(part, !multi_part && (version & kTiledFlag)))
      chunks = sum(chunks, *n);
    if (!multi_part) break;
  }
  if (chunks > r.left() / 8)
    r.fail(
        fmt::format("its headers claim {} chunks, whose offsets alone need 8 bytes each, and "
                    "{} bytes follow the headers",
                    chunks, r.left()));
}

}  // namespace crease
