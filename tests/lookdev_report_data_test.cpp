// SPDX-License-Identifier: Apache-2.0
// The lookdev report's files: the page written from the copy embedded in the program, names that
// cannot break out of the data script (a variant called `</script><b>x`), and the packed pixels
// decoding back to the image's float16 values.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Imath/half.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include "lookdev/report.h"
#include "lookdev/report_data.h"
#include "nodes/image/image.h"
#include "tests/test_support.h"

namespace crease::lookdev {
namespace {
namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The JSON a data script passes to creaseReport.NAME(...).
nlohmann::json call_arguments(const std::string& script, const std::string& name) {
  const std::string head = "creaseReport." + name + "(";
  EXPECT_EQ(script.rfind(head, 0), 0u) << script.substr(0, 80);
  const std::size_t end = script.rfind(");");
  return nlohmann::json::parse("[" + script.substr(head.size(), end - head.size()) + "]");
}

std::vector<unsigned char> unbase64(const std::string& text) {
  std::vector<unsigned char> out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    int v = c >= 'A' && c <= 'Z'   ? c - 'A'
            : c >= 'a' && c <= 'z' ? c - 'a' + 26
            : c >= '0' && c <= '9' ? c - '0' + 52
            : c == '+'             ? 62
            : c == '/'             ? 63
                                   : -1;
    if (v < 0) continue;
    bits = (bits << 6) | std::uint32_t(v);
    if ((count += 6) >= 8) {
      count -= 8;
      out.push_back((unsigned char)((bits >> count) & 0xff));
    }
  }
  return out;
}

/// pack_planes' format with 4-byte values (encode_rgb()) undone as report.js undoes it.
std::vector<float> unpack(const std::string& text, std::size_t values) {
  const std::vector<unsigned char> deflated = unbase64(text);
  std::vector<unsigned char> raw(values * 4);
  uLongf size = uLongf(raw.size());
  EXPECT_EQ(uncompress(raw.data(), &size, deflated.data(), uLong(deflated.size())), Z_OK);
  EXPECT_EQ(size, raw.size());
  std::vector<float> out(values);
  const std::size_t n = values / 3;
  for (std::size_t p = 0; p < 3; ++p) {
    std::uint32_t previous = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = p * n + i;
      std::uint32_t delta = 0;
      for (std::size_t b = 0; b < 4; ++b) delta |= std::uint32_t(raw[b * values + k]) << (8 * b);
      previous += delta;
      std::memcpy(&out[k], &previous, sizeof previous);
    }
  }
  return out;
}

Image ramp(int w, int h, float scale) {
  Image image(Rect::from_size(w, h), 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      image.at(x, y, 0) = scale * float(x) / float(w);
      image.at(x, y, 1) = scale * float(y) / float(h);
      image.at(x, y, 2) = scale * 0.1f + (x == 0 && y == 0 ? 1e6f : 0.0f);  // beyond half's range
      image.at(x, y, 3) = 1;
    }
  return image;
}

ReportInput hostile_input() {
  ReportInput in;
  in.title = "look.json</title><script>alert(1)</script>";
  in.command = "crease lookdev 'a b' -o \"out\" && echo <b>&amp;";
  in.cameras = {"cam</script>"};
  in.variants = {"base", "</script><b>x"};
  in.lightings = {{"key\u2028line", "", 0}, {"orbit.00", "orbit", 0}};
  in.reference = 0;
  in.reference_label = "variant base";
  for (int l = 0; l < 2; ++l)
    for (int v = 0; v < 2; ++v) {
      ReportCell c;
      c.lighting = l;
      c.variant = v;
      c.exr = "renders/x/" + in.variants[std::size_t(v)] + ".exr";
      if (l == 1 && v == 1)
        c.error = "render failed: <img src=x onerror=alert(1)>";
      else
        c.beauty = ramp(6, 4, float(1 + l + v));
      if (v == 1 && l == 0) {
        c.metrics = ReportMetrics{0.25, std::numeric_limits<double>::infinity(), 0.01};
        c.differences["flip"] = "differences/x/</script>.png";
      }
      in.cells.push_back(std::move(c));
    }
  return in;
}

TEST(ReportData, HostileNamesStayInsideTheirStrings) {
  test::TempDir dir;
  const ReportInput in = hostile_input();
  write_report(dir.path(), in);
  const std::string script = read_text(dir / "report/data.js");
  EXPECT_EQ(script.find('<'), std::string::npos);
  EXPECT_EQ(script.find('>'), std::string::npos);
  EXPECT_EQ(script.find('&'), std::string::npos);
  for (unsigned char c : script) EXPECT_LT(c, 0x80) << "data.js is ASCII";
  const nlohmann::json data = call_arguments(script, "data")[0];
  EXPECT_EQ(data["title"], in.title);
  EXPECT_EQ(data["command"], in.command);
  EXPECT_EQ(data["cameras"][0], "cam</script>");
  EXPECT_EQ(data["variants"][1], "</script><b>x");
  EXPECT_EQ(data["lightings"][0]["name"], "key\u2028line");
  EXPECT_EQ(data["lightings"][1]["sweep"], "orbit");
  EXPECT_EQ(data["cells"][3]["error"], in.cells[3].error);
  EXPECT_TRUE(data["cells"][3]["pixels"].is_null());
  EXPECT_EQ(data["cells"][1]["metrics"]["psnr_db"], "inf");
  EXPECT_EQ(data["cells"][1]["differences"]["flip"], "differences/x/</script>.png");
  // The page itself holds no data: it is the source file, as embedded in the program.
  EXPECT_EQ(read_text(dir / "index.html"),
            read_text(fs::path(CREASE_SOURCE_DIR) / "lookdev/report/index.html"));
  EXPECT_EQ(read_text(dir / "report/report.js"),
            read_text(fs::path(CREASE_SOURCE_DIR) / "lookdev/report/report.js"));
  EXPECT_EQ(read_text(dir / "report/report.css"),
            read_text(fs::path(CREASE_SOURCE_DIR) / "lookdev/report/report.css"));
}

TEST(ReportData, PixelsDecodeToTheirFloatValues) {
  test::TempDir dir;
  const ReportInput in = hostile_input();
  write_report(dir.path(), in);
  const nlohmann::json data = call_arguments(read_text(dir / "report/data.js"), "data")[0];
  const nlohmann::json args = call_arguments(read_text(dir / "report/cells/2.js"), "pixels");
  EXPECT_EQ(args[0], 2);
  EXPECT_EQ(data["cells"][2]["width"], 6);
  EXPECT_EQ(data["cells"][2]["height"], 4);
  const Image& beauty = in.cells[2].beauty;
  const std::vector<float> rgb = unpack(args[1].get<std::string>(), 6 * 4 * 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(rgb[std::size_t(c * 24 + y * 6 + x)], beauty.at(x, y, c)) << x << "," << y;
      }
  // Every view of the config is listed; the shipped views are all copies or programs, and every
  // program has its file.
  EXPECT_EQ(data["views"].size(), 6u);
  for (const auto& v : data["views"]) {
    EXPECT_NE(v["kind"], "lattice") << v["view"];
    EXPECT_EQ(v["kind"] == "identity", v["file"].is_null()) << v["view"];
  }
}

TEST(ReportData, ScriptJsonEscapesMarkup) {
  EXPECT_EQ(script_json("</script><b>&"), R"("\u003c/script\u003e\u003cb\u003e\u0026")");
  EXPECT_EQ(script_json("é\u2028"), R"("\u00e9\u2028")");
  EXPECT_EQ(report_number(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
}  // namespace crease::lookdev
