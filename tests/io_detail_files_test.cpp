// SPDX-License-Identifier: Apache-2.0
// The expression space's files: markers CSV, EXAMPLES.json, WEIGHTS.json, frame sets and frame
// tokens, and normal/difference maps as files. Every parser's round trip, and every error: each
// must be BadInput and name the file and the line or JSON location.
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/data_image_file.h"
#include "io/examples_file.h"
#include "io/frame_set.h"
#include "io/image_file.h"
#include "io/json_file.h"
#include "io/marker_file.h"
#include "io/weights_file.h"
#include "nodes/error.h"
#include "tests/expect_error.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::TempDir;

fs::path write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

using crease::test::expect_bad_input;

template <class F>
void expect_processing(F&& f) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Processing) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Markers CSV

Markers markers_of(std::vector<std::string> names, Eigen::MatrixXd positions) {
  Markers m;
  m.names = std::move(names);
  m.positions = std::move(positions);
  return m;
}

TEST(MarkerFile, RoundTripKeepsNamesOrderAndExactValues) {
  TempDir dir;
  Eigen::MatrixXd p2(4, 2);
  p2 << 0.1, 1.0 / 3, -123.456789012345678, 1e-300, 4096.5, -0.0, 1e300, 2.5e-8;
  Markers two = markers_of({"brow_l", "has,comma", "say \"ah\"", " padded "}, p2);
  Eigen::MatrixXd p3(2, 3);
  p3 << 1, 2, 3, -0.7071067811865476, 0.7071067811865476, 1e-17;
  Markers three = markers_of({"nose", "chin"}, p3);
  for (const Markers* m : {&two, &three}) {
    fs::path path = dir / (m->dimensions() == 2 ? "m2.csv" : "m3.csv");
    {
      AtomicOutput out(path, {});
      write_marker_file(out, *m);
    }
    Markers back = read_marker_file(path);
    EXPECT_EQ(back.names, m->names);
    ASSERT_EQ(back.dimensions(), m->dimensions());
    EXPECT_EQ(back.positions, m->positions);  // bit for bit
  }
}

TEST(MarkerFile, ReadsWhatHandsAndSpreadsheetsWrite) {
  TempDir dir;
  fs::path path = write(dir / "hand.csv",
                        "\xEF\xBB\xBF"
                        " Name , X ,Y\r\n"
                        "\r\n"
                        "brow_l, 10.5 ,+20\r\n"
                        "\"mouth, corner\",-3e2,4\r\n"
                        "   \n"
                        "\"q\"\"uote\" , 0 , 1\n");
  Markers m = read_marker_file(path);
  EXPECT_EQ(m.names, (std::vector<std::string>{"brow_l", "mouth, corner", "q\"uote"}));
  ASSERT_EQ(m.dimensions(), 2);
  EXPECT_EQ(m.positions(0, 0), 10.5);
  EXPECT_EQ(m.positions(0, 1), 20);
  EXPECT_EQ(m.positions(1, 0), -300);
  EXPECT_EQ(m.positions(2, 1), 1);
}

TEST(MarkerFile, ErrorsNameTheFileAndLine) {
  TempDir dir;
  auto bad = [&](const std::string& text, std::initializer_list<std::string> needles) {
    fs::path path = write(dir / "markers.csv", text);
    std::vector<std::string> all{path.string()};
    all.insert(all.end(), needles.begin(), needles.end());
    try {
      read_marker_file(path);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
      for (const std::string& n : all)
        EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << n << " in " << e.what();
    }
  };
  bad("", {"is empty", "name,x,y"});
  bad("\n\n", {"is empty"});
  bad("nose,1,2\n", {":1:", "header name,x,y"});
  bad("name,x\nnose,1\n", {":1:", "header"});
  bad("name,x,y,z,w\n", {":1:", "header"});
  bad("name,x,y\n", {"holds no markers"});
  bad("name,x,y\nnose,1,2\nchin,1\n", {":3:", "2 fields", "3"});
  bad("name,x,y\nnose,1,2\nchin,1,2,3\n", {":3:", "4 fields"});
  bad("name,x,y,z\nnose,1,2\n", {":2:", "3 fields", "name,x,y,z"});
  bad("name,x,y\nnose,1,nan\n", {":2:", "y of 'nose'", "not a finite number"});
  bad("name,x,y\nnose,inf,1\n", {":2:", "x of 'nose'", "not a finite number"});
  bad("name,x,y\nnose,1e999,1\n", {":2:", "x of 'nose'", "not a"});
  bad("name,x,y\nnose,abc,1\n", {":2:", "'abc', not a number"});
  bad("name,x,y\nnose,,1\n", {":2:", "not a number"});
  bad("name,x,y\nnose,1,2\nchin,3,4\n\nnose,5,6\n", {":5:", "'nose' appears twice", "line 2"});
  bad("name,x,y\n,1,2\n", {":2:", "no name"});
  bad("name,x,y\n\"nose,1,2\n", {":2:", "no closing quote"});
  bad("name,x,y\n\"nose\"x,1,2\n", {":2:", "after a closing quote"});
  expect_bad_input([&] { read_marker_file(dir / "absent.csv"); }, {"absent.csv", "no such file"});
  expect_bad_input([&] { read_marker_file(dir.path()); }, {"is a folder"});
}

TEST(MarkerFile, AtMostTenThousandMarkers) {
  // A 10⁶-marker layout kept `markers detect` busy for minutes: the file is refused at the row
  // past the limit, and a file of exactly the limit reads.
  TempDir dir;
  std::string text = "name,x,y\n";
  for (int i = 0; i < kMaxMarkers; ++i) text += fmt::format("m{},{},{}\n", i, i % 100, i / 100);
  const fs::path full = write(dir / "full.csv", text);
  EXPECT_EQ(read_marker_file(full).size(), kMaxMarkers);
  const fs::path over = write(dir / "over.csv", text + "one_more,1,2\n");
  std::string message;
  EXPECT_EQ(test::error_kind_of([&] { read_marker_file(over); }, &message), ErrorKind::BadInput);
  EXPECT_NE(message.find(fmt::format("over.csv:{}: more than 10000 markers", kMaxMarkers + 2)),
            std::string::npos)
      << message;
}

TEST(MarkerFile, WriterRefusesWhatCouldNotBeReadBack) {
  TempDir dir;
  auto attempt = [&](const Markers& m) {
    AtomicOutput out(dir / "out.csv", {});
    write_marker_file(out, m);
  };
  Eigen::MatrixXd p(2, 2);
  p << 1, 2, 3, std::numeric_limits<double>::quiet_NaN();
  expect_processing([&] { attempt(markers_of({"a", "b"}, p)); });
  p(1, 1) = 4;
  expect_processing([&] { attempt(markers_of({"a", "a"}, p)); });
  expect_processing([&] { attempt(markers_of({"a", "line\nbreak"}, p)); });
  expect_processing([&] {
    attempt(markers_of({"a", "b", "c", "d"}, Eigen::MatrixXd::Zero(4, 4)));
  });
  EXPECT_FALSE(fs::exists(dir / "out.csv"));  // nothing left behind
}

// ---------------------------------------------------------------------------------------------
// JSON files

TEST(JsonFile, SyntaxErrorsGiveLineAndColumn) {
  TempDir dir;
  // The missing comma is noticed when the second key, "b" at line 3 columns 3-5, has been read:
  // the place given is the last character read, as nlohmann's own messages give it.
  fs::path path = write(dir / "bad.json", "{\n  \"a\": 1\n  \"b\": 2\n}\n");
  expect_bad_input([&] { read_json_file(path); }, {path.string() + ":3:5:", "not valid JSON"});
  fs::path truncated = write(dir / "cut.json", "{\"a\": [1, 2,");
  expect_bad_input([&] { read_json_file(truncated); }, {truncated.string() + ":1:13:"});
  fs::path empty = write(dir / "empty.json", "");
  expect_bad_input([&] { read_json_file(empty); }, {empty.string() + ":1:1:"});
}

// A number beyond a double's range is bad input at its place, as a syntax error is (nlohmann
// reports it as a range error, without a place).
TEST(JsonFile, ANumberBeyondADoublesRangeIsBadInputAtItsPlace) {
  TempDir dir;
  fs::path path = write(dir / "huge.json", "{\"steps\": [],\n \"x\": 1E4444}\n");
  expect_bad_input([&] { read_json_file(path); },
                   {path.string() + ":2:7:", "not valid JSON", "'1E4444'", "beyond a double"});
  fs::path negative = write(dir / "negative.json", "[-2e999]");
  expect_bad_input([&] { read_json_file(negative); }, {negative.string() + ":1:2:", "'-2e999'"});
}

TEST(JsonFile, RepeatedKeysAreErrorsWithTheirPath) {
  TempDir dir;
  fs::path path = write(dir / "dup.json", R"({"a": [{"x": 1}, {"y": 2, "y": 3}]})");
  expect_bad_input([&] { read_json_file(path); },
                   {path.string(), "a[1]: the key \"y\" appears twice"});
  fs::path top = write(dir / "top.json", R"({"k": 1, "k": 2})");
  expect_bad_input([&] { read_json_file(top); }, {"the document: the key \"k\" appears twice"});
}

// ---------------------------------------------------------------------------------------------
// Weights

TEST(WeightsFile, RoundTripWithRegionsIsExact) {
  TempDir dir;
  Weights w;
  w.names = {"neutral", "brow_raise", "smile"};
  w.global.values = {0.1, 1.0 / 3, 1 - 0.1 - 1.0 / 3};
  w.global.residual = 1.25e-7;
  WeightVector forehead{{0, 1, 0}, 0.5, "masks/forehead.exr"};
  WeightVector mouth{{0.25, 0, 0.75}, std::nullopt, ""};
  w.regions = {forehead, mouth};
  fs::path path = dir / "w.json";
  {
    AtomicOutput out(path, {});
    write_weights_file(out, w);
  }
  Weights back = read_weights_file(path, w.names);
  EXPECT_EQ(back.global.values, w.global.values);
  EXPECT_EQ(back.global.residual, w.global.residual);
  ASSERT_EQ(back.regions.size(), 2u);
  EXPECT_EQ(back.regions[0].values, forehead.values);
  EXPECT_EQ(back.regions[0].residual, 0.5);
  EXPECT_EQ(back.regions[0].mask, "masks/forehead.exr");
  EXPECT_EQ(back.regions[1].values, mouth.values);
  EXPECT_FALSE(back.regions[1].residual);
  EXPECT_EQ(back.regions[1].mask, "");

  // The file is the contract's shape, names in the expression space's order.
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_LT(text.find("\"neutral\""), text.find("\"brow_raise\""));
  EXPECT_NE(text.find("\"residual\""), std::string::npos);
}

TEST(WeightsFile, AbsentNamesAreZeroAndNormalizeRescales) {
  TempDir dir;
  const std::vector<std::string> names{"neutral", "a", "b"};
  fs::path sparse = write(dir / "sparse.json", R"({"weights": {"b": 1}})");
  Weights w = read_weights_file(sparse, names);
  EXPECT_EQ(w.global.values, (std::vector<double>{0, 0, 1}));
  EXPECT_FALSE(w.global.residual);

  fs::path doubled = write(dir / "doubled.json", R"({"weights": {"neutral": 0.5, "a": 1.5}})");
  expect_bad_input([&] { read_weights_file(doubled, names); },
                   {doubled.string(), "weights: the weights sum to 2, not 1", "--normalize"});
  w = read_weights_file(doubled, names, {true});
  EXPECT_EQ(w.global.values, (std::vector<double>{0.25, 0.75, 0}));

  // A solver's rounding just below zero is zero.
  fs::path rounding = write(dir / "rounding.json", R"({"weights": {"a": -1e-14, "b": 1}})");
  EXPECT_EQ(read_weights_file(rounding, names).global.values, (std::vector<double>{0, 0, 1}));
}

TEST(WeightsFile, ErrorsNameTheFileAndPlace) {
  TempDir dir;
  const std::vector<std::string> names{"neutral", "brow_raise", "smile"};
  auto bad = [&](const std::string& text, std::initializer_list<std::string> needles,
                 bool normalize = false) {
    fs::path path = write(dir / "weights.json", text);
    std::vector<std::string> all{path.string()};
    all.insert(all.end(), needles.begin(), needles.end());
    try {
      read_weights_file(path, names, {normalize});
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
      for (const std::string& n : all)
        EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << n << " in " << e.what();
    }
  };
  bad(R"({"weights": {"neutral": 0.5, "brow_raize": 0.25, "frown": 0.25}})",
      {"weights: unknown names brow_raize, frown", "neutral, brow_raise, smile"});
  bad(R"({"weights": {"neutral": 1.2, "smile": -0.2}})",
      {"weights.smile: the weight -0.2 is negative"});
  bad(R"({"weights": {"neutral": 0.5, "smile": 0.4}})", {"sum to 0.9"});
  bad(R"({"weights": {"neutral": 0}})", {"every weight is 0"}, true);
  // A sum past what a double holds made every normalized weight 0 (or NaN).
  bad(R"({"weights": {"neutral": 1e308, "smile": 1e308}})", {"more than a number can hold"}, true);
  bad(R"({"weights": {"neutral": "1"}})", {"weights.neutral: expected a number"});
  bad(R"({"weights": [1, 0]})", {"weights: expected an object of name: weight"});
  bad(R"({"weight": {"neutral": 1}})", {"unknown key weight", "weights, residual, regions"});
  bad(R"({"residual": 0.1})", {"the document: missing the key \"weights\""});
  bad(R"({"weights": {"neutral": 1}, "residual": -1})", {"residual: the residual -1 is negative"});
  bad(R"({"weights": {"neutral": 1}, "regions": []})", {"regions: expected at least 1"});
  bad(R"({"weights": {"neutral": 1}, "regions": [{"weights": {"neutral": 1}}, {"weights": {"smile": 2}}]})",
      {"regions[1].weights: the weights sum to 2"});
  bad(R"({"weights": {"neutral": 1}, "regions": [{"mask": 3, "weights": {"neutral": 1}}]})",
      {"regions[0].mask: expected a mask file name"});
  bad(R"({"weights": {"neutral": 0.5, "neutral": 0.5}})",
      {"weights: the key \"neutral\" appears twice"});
  bad("{\"weights\": {\"neutral\": 1,}}\n", {":1:27:", "not valid JSON"});
  bad("[1, 2]", {"the document: expected an object"});
  expect_bad_input([&] { read_weights_file(dir / "none.json", names); },
                   {"none.json", "no such file"});
}

// ---------------------------------------------------------------------------------------------
// EXAMPLES.json

/// A small difference map with a given data window; values tag the example.
void write_detail(const fs::path& path, const Rect& window, float tag) {
  Image pixels(window, 4);
  for (int y = window.y0; y < window.y1; ++y)
    for (int x = window.x0; x < window.x1; ++x) {
      float* p = pixels.pixel(x, y);
      p[0] = tag, p[1] = float(x) * 0.01f, p[2] = float(y) * -0.01f, p[3] = 1;
    }
  ImageHeader header;
  header.format = "openexr";
  header.display_window = Rect::from_size(64, 48);
  header.channel_names = {"R", "G", "B", "A"};
  fs::create_directories(path.parent_path());
  AtomicOutput out(path, {});
  write_image(out, pixels, header, {});
}

void write_mask(const fs::path& path, const Rect& window, float value) {
  Image pixels(window, 1, value);
  ImageHeader header;
  header.format = "openexr";
  header.display_window = window;
  header.channel_names = {"Y"};
  AtomicOutput out(path, {});
  write_image(out, pixels, header, {});
}

constexpr Rect kWindow{4, 2, 36, 26};

/// A valid expression space in dir/space: neutral + two examples, markers listed in different
/// orders, a rigid set and two regions. Returns the EXAMPLES.json path.
fs::path write_space(const TempDir& dir, const std::string& json = {}) {
  const fs::path space = dir / "space";
  write(space / "markers/neutral.csv",
        "name,x,y\nnose,10,10\nbrow_l,5,3\nbrow_r,15,3\nchin,10,20\n");
  write(space / "markers/brow.csv", "name,x,y\nchin,10,20\nbrow_r,15,1\nbrow_l,5,1\nnose,10,10\n");
  write(space / "markers/smile.csv", "name,x,y\nnose,10,10\nbrow_l,5,3\nbrow_r,15,3\nchin,10,22\n");
  write_detail(space / "maps/brow.exr", kWindow, 0.25f);
  write_detail(space / "maps/smile.exr", kWindow, -0.5f);
  write_mask(space / "maps/upper.exr", kWindow, 0.5f);
  write_mask(space / "maps/lower.exr", Rect::from_size(64, 48), 0.5f);
  return write(space / "EXAMPLES.json", json.empty() ? R"({
  "neutral": {"markers": "markers/neutral.csv"},
  "examples": [
    {"name": "brow_raise", "markers": "markers/brow.csv", "detail": "maps/brow.exr"},
    {"name": "smile", "markers": "markers/smile.csv", "detail": "maps/smile.exr"}
  ],
  "rigid": ["nose"],
  "regions": [
    {"mask": "maps/upper.exr", "markers": ["brow_l", "brow_r"]},
    {"mask": "maps/lower.exr", "markers": ["chin"]}
  ]
})"
                                                     : json);
}

TEST(ExamplesFile, ReadsTheSpaceWithMarkersInTheNeutralsOrder) {
  TempDir dir;
  const fs::path path = write_space(dir);
  ExampleSet set = read_examples_file(path);
  EXPECT_EQ(set.neutral.names, (std::vector<std::string>{"nose", "brow_l", "brow_r", "chin"}));
  ASSERT_EQ(set.examples.size(), 2u);
  EXPECT_EQ(set.weight_names(), (std::vector<std::string>{"neutral", "brow_raise", "smile"}));
  // brow.csv lists its markers in another order; they are matched by name.
  EXPECT_EQ(set.examples[0].markers.names, set.neutral.names);
  Eigen::MatrixXd brow(4, 2);
  brow << 10, 10, 5, 1, 15, 1, 10, 20;
  EXPECT_EQ(set.examples[0].markers.positions, brow);
  EXPECT_EQ(set.examples[1].markers.positions(3, 1), 22);
  EXPECT_EQ(set.examples[1].detail_file, path.parent_path() / "maps/smile.exr");
  EXPECT_EQ(set.data_window, kWindow);
  EXPECT_EQ(set.rigid, (std::vector<std::string>{"nose"}));
  ASSERT_EQ(set.regions.size(), 2u);
  EXPECT_EQ(set.regions[1].mask, "maps/lower.exr");
  EXPECT_EQ(set.regions[0].markers, (std::vector<std::string>{"brow_l", "brow_r"}));

  ImageFile smile = read_detail(set, 1);
  EXPECT_EQ(smile.pixels.bounds(), kWindow);
  EXPECT_EQ(smile.pixels.at(10, 5, 0), -0.5f);
  Image lower = read_region_mask(set, 1);
  EXPECT_TRUE(lower.bounds().contains(kWindow));
  EXPECT_EQ(lower.at(10, 5, 0), 0.5f);
}

TEST(ExamplesFile, AbsolutePathsAndNoOptionalKeys) {
  TempDir dir;
  write_space(dir);
  const fs::path space = dir / "space";
  const std::string json = fmt::format(
      R"({{"neutral": {{"markers": "{}"}}, "examples": [{{"name": "smile", "markers": "{}", "detail": "maps/smile.exr"}}]}})",
      (space / "markers/neutral.csv").string(), (space / "markers/smile.csv").string());
  fs::path path = write(dir / "elsewhere/EXAMPLES.json", json);
  write_detail(dir / "elsewhere/maps/smile.exr", kWindow, 1);
  ExampleSet set = read_examples_file(path);
  EXPECT_EQ(set.examples[0].markers_file, space / "markers/smile.csv");
  EXPECT_TRUE(set.rigid.empty());
  EXPECT_TRUE(set.regions.empty());
}

TEST(ExamplesFile, ErrorsNameTheFileAndPlace) {
  TempDir dir;
  write_space(dir);
  const fs::path space = dir / "space";
  const std::string neutral = R"("neutral": {"markers": "markers/neutral.csv"})";
  const std::string brow =
      R"({"name": "brow_raise", "markers": "markers/brow.csv", "detail": "maps/brow.exr"})";
  auto bad = [&](const std::string& json, std::initializer_list<std::string> needles) {
    fs::path path = write(space / "EXAMPLES.json", json);
    std::vector<std::string> all{path.string()};
    all.insert(all.end(), needles.begin(), needles.end());
    try {
      read_examples_file(path);
      ADD_FAILURE() << "no error for: " << json;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
      for (const std::string& n : all)
        EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << n << " in " << e.what();
    }
  };
  auto with = [&](const std::string& examples, const std::string& extra = {}) {
    return "{" + neutral + ", \"examples\": [" + examples + "]" + extra + "}";
  };

  // A missing comma before "markers" (line 4, columns 18-26): placed at the token's end.
  bad("{\n  \"neutral\": {\"markers\": \"markers/neutral.csv\"},\n  \"examples\": [\n    "
      "{\"name\": \"x\" \"markers\": \"a.csv\"}\n  ]\n}\n",
      {":4:26:", "not valid JSON"});
  bad(with(""), {"examples: holds no examples"});
  bad("{" + neutral + "}", {"the document: missing the key \"examples\""});
  bad(R"({"examples": [)" + brow + "]}", {"missing the key \"neutral\""});
  bad(with(brow + ", " + brow),
      {"examples[1].name: \"brow_raise\" is also the name of examples[0]"});
  bad(with(R"({"name": "neutral", "markers": "markers/brow.csv", "detail": "maps/brow.exr"})"),
      {"examples[0].name: \"neutral\" names the neutral"});
  bad(with(R"({"name": 7, "markers": "markers/brow.csv", "detail": "maps/brow.exr"})"),
      {"examples[0].name: expected a name (a string), got 7"});
  bad(with(
          R"({"name": "a", "markers": "markers/brow.csv", "detail": "maps/brow.exr", "mask": "m"})"),
      {"examples[0]: unknown key mask"});
  bad(with(R"({"name": "a", "markers": "markers/none.csv", "detail": "maps/brow.exr"})"),
      {"examples[0].markers:", "none.csv: no such file"});
  bad(with(R"({"name": "a", "markers": "markers/brow.csv", "detail": "maps/none.exr"})"),
      {"examples[0].detail:", "none.exr: no such file"});
  bad(R"({"neutral": {"markers": "markers/none.csv"}, "examples": [)" + brow + "]}",
      {"neutral.markers:", "none.csv: no such file"});

  // Marker names that differ from the neutral's: the missing and the extra are listed.
  write(space / "markers/partial.csv", "name,x,y\nnose,1,1\nchin,2,2\nwart,3,3\n");
  bad(with(R"({"name": "a", "markers": "markers/partial.csv", "detail": "maps/brow.exr"})"),
      {"examples[0].markers:", "partial.csv: its markers do not match the neutral's", "neutral.csv",
       "lacks brow_l, brow_r", "has wart"});
  write(space / "markers/three_d.csv",
        "name,x,y,z\nnose,1,1,1\nbrow_l,1,1,1\nbrow_r,1,1,1\nchin,1,1,1\n");
  bad(with(R"({"name": "a", "markers": "markers/three_d.csv", "detail": "maps/brow.exr"})"),
      {"three_d.csv: holds 3D markers but the neutral", "holds 2D"});
  write(space / "markers/bad_row.csv", "name,x,y\nnose,1,1\nbrow_l,nan,1\n");
  bad(with(R"({"name": "a", "markers": "markers/bad_row.csv", "detail": "maps/brow.exr"})"),
      {"bad_row.csv:3:", "not a finite number"});

  // Difference maps of different sizes: both files named.
  write_detail(space / "maps/small.exr", Rect{4, 2, 30, 26}, 0);
  bad(with(brow + R"(, {"name": "b", "markers": "markers/smile.csv", "detail": "maps/small.exr"})"),
      {"examples[1].detail:", "small.exr covers 26x24 at (4, 2)",
       "brow.exr (examples[0]) covers 32x24"});
  write(space / "maps/text.exr", "not an image");
  bad(with(R"({"name": "a", "markers": "markers/brow.csv", "detail": "maps/text.exr"})"),
      {"examples[0].detail:", "text.exr"});

  bad(with(brow, R"(, "rigid": ["nose", "ear_l", "ear_r"])"),
      {"rigid: the neutral", "has no markers ear_l, ear_r"});
  bad(with(brow, R"(, "rigid": ["nose", "nose"])"), {"rigid[1]: \"nose\" is listed twice"});
  bad(with(brow, R"(, "regions": [{"mask": "maps/upper.exr", "markers": ["cheek"]}])"),
      {"regions[0].markers: the neutral", "has no marker cheek"});
  bad(with(brow, R"(, "regions": [{"mask": "maps/upper.exr", "markers": []}])"),
      {"regions[0].markers: names no markers"});
  write_mask(space / "maps/tiny.exr", Rect::from_size(8, 8), 1);
  bad(with(brow, R"(, "regions": [{"mask": "maps/tiny.exr", "markers": ["chin"]}])"),
      {"regions[0].mask:", "tiny.exr: the mask covers 8x8 at (0, 0)"});
  bad(with(brow, R"(, "regions": [{"mask": "maps/none.exr", "markers": ["chin"]}])"),
      {"regions[0].mask:", "none.exr: no such file"});
  bad(with(brow, R"(, "region": [])"), {"unknown key region", "regions"});
}

// ---------------------------------------------------------------------------------------------
// Normal and difference maps as files

TEST(DataImageFile, ChannelsMasksAndOutputNames) {
  TempDir dir;
  // A file with a normal layer, another channel and no RGB: the layer must be named.
  Image pixels(kWindow, 4, 0.5f);
  ImageHeader header;
  header.format = "openexr";
  header.display_window = kWindow;
  header.channel_names = {"N.x", "N.y", "N.z", "Z"};
  {
    AtomicOutput out(dir / "layer.exr", {});
    write_image(out, pixels, header, {});
  }
  expect_bad_input([&] { read_vector_image(dir / "layer.exr"); }, {"layer.exr", "--channels"});
  ImageFile n = read_vector_image(dir / "layer.exr", "N");
  ASSERT_EQ(n.pixels.channels(), 4);  // A = 1 added
  EXPECT_EQ(n.pixels.at(kWindow.x0, kWindow.y0, 3), 1.0f);
  EXPECT_EQ(n.pixels.at(kWindow.x0, kWindow.y0, 2), 0.5f);
  expect_bad_input([&] { read_vector_image(dir / "layer.exr", "N.x,N.y"); },
                   {"layer.exr", "needs 3 (xyz) or 4"});

  write_mask(dir / "mask.exr", Rect{0, 0, 20, 20}, 1);
  expect_bad_input([&] { read_mask_image(dir / "mask.exr", kWindow, "normals.exr"); },
                   {"mask.exr", "covers 20x20 at (0, 0)", "normals.exr covers 32x24"});
  expect_bad_input([&] { require_exr_output("out.png", "difference maps"); },
                   {"out.png: difference maps are written as float EXR"});
  require_exr_output("out.EXR", "difference maps");
}

// ---------------------------------------------------------------------------------------------
// Frame sets and tokens

TEST(FrameSet, ParsesRangesStepsAndLists) {
  auto range = [](int a, int b, int step = 1) {
    std::vector<int> v;
    for (int f = a; f <= b; f += step) v.push_back(f);
    return v;
  };
  EXPECT_EQ(parse_frame_set("1001-1100"), range(1001, 1100));
  EXPECT_EQ(parse_frame_set("1-100x2"), range(1, 99, 2));
  EXPECT_EQ(parse_frame_set("1-10x3"), (std::vector<int>{1, 4, 7, 10}));
  std::vector<int> listed{1, 5};
  for (int f = 10; f <= 20; ++f) listed.push_back(f);
  EXPECT_EQ(parse_frame_set("1,5,10-20"), listed);
  EXPECT_EQ(parse_frame_set("42"), (std::vector<int>{42}));
  EXPECT_EQ(parse_frame_set(" 7 , 3 ,5-5"), (std::vector<int>{3, 5, 7}));  // sorted, spaces ok
  EXPECT_EQ(parse_frame_set("1-5,3,4-6"), range(1, 6));                    // each frame once
  EXPECT_EQ(parse_frame_set("-10--8"), (std::vector<int>{-10, -9, -8}));
  EXPECT_EQ(parse_frame_set("-2-2"), range(-2, 2));
  EXPECT_EQ(parse_frame_set("0001-0003"), range(1, 3));
  EXPECT_EQ(
      parse_frame_set("2147483647,-2147483648,0,-1,0"),
      (std::vector<int>{std::numeric_limits<int>::min(), -1, 0, std::numeric_limits<int>::max()}));
}

// Random sets of ranges, steps and single frames, dense and sparse, against a std::set of the
// frames each item names: the same frames, in order, each once.
TEST(FrameSet, RandomSetsHoldEachNamedFrameOnceInOrder) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int spread = trial % 3 == 0 ? 2000000000 : (trial % 3 == 1 ? 500 : 40);
    std::uniform_int_distribution<int> start(-spread / 2, spread / 2), length(0, 60), step(1, 4),
        items(1, 6);
    std::string text;
    std::set<int> expected;
    for (int i = 0, n = items(rng); i < n; ++i) {
      const int a = start(rng), len = length(rng), by = step(rng);
      const int b = a + len;
      text += fmt::format("{}{}-{}x{}", i ? "," : "", a, b, by);
      for (std::int64_t f = a; f <= b; f += by) expected.insert(int(f));
    }
    EXPECT_EQ(parse_frame_set(text), std::vector<int>(expected.begin(), expected.end())) << text;
  }
}

TEST(FrameSet, MalformedSetsAreErrorsQuotingThem) {
  for (const char* text : {"", "  ", "1-", "-", "a", "1-5x0", "1-5x-1", "1-5x", "5-1", "1,,2", "1,",
                           "1-5y", "1 5", "x2", "1-2-3", "99999999999", "1-20000000", "1.5"}) {
    SCOPED_TRACE(text);
    try {
      parse_frame_set(text);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput);
      if (std::string(text).find_first_not_of(' ') != std::string::npos) {
        EXPECT_NE(std::string(e.what()).find(std::string("'") + text + "'"), std::string::npos)
            << e.what();
      }
    }
  }
}

TEST(FrameTokens, ExpandEveryConvention) {
  struct Case {
    const char* path;
    int frame;
    const char* expected;
  };
  const Case cases[] = {
      {"img.####.exr", 42, "img.0042.exr"},
      {"img.#.exr", 42, "img.42.exr"},
      {"img.##.exr", 12345, "img.12345.exr"},  // padding is a minimum, never a truncation
      {"img.@@@.exr", 7, "img.007.exr"},
      {"img.@.exr", 1001, "img.1001.exr"},
      {"img.%04d.exr", 42, "img.0042.exr"},
      {"img.%d.exr", 42, "img.42.exr"},
      {"img.$F4.exr", 42, "img.0042.exr"},
      {"img.$F.exr", 42, "img.42.exr"},
      {"$FPS/img_$F3.exr", 5, "$FPS/img_005.exr"},  // $FPS is Houdini's, not a frame
      {"img.####.exr", -7, "img.-0007.exr"},
      {"shots/####/a.%03d.exr", 12, "shots/0012/a.012.exr"},
      {"100%.exr", 3, "100%.exr"},
      {"a%4d.exr", 3, "a%4d.exr"},  // space padding: not a frame token
      {"plain.exr", 9, "plain.exr"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(expand_frame_path(c.path, c.frame), c.expected) << c.path;
    EXPECT_EQ(has_frame_token(c.path), std::string(c.path) != c.expected || c.frame == 0) << c.path;
  }
  EXPECT_TRUE(has_frame_token("a.$F"));
  EXPECT_FALSE(has_frame_token("a.$FSTART.exr"));
}

TEST(FrameTokens, PaddingBeyondSixteenDigitsIsBadInputNamingTheToken) {
  // 16 digits are the most a token may ask for; beyond, every convention is refused, including
  // widths that overflow an int (4294967297 once read as 1).
  EXPECT_EQ(expand_frame_path("a.%016d.exr", 7), "a.0000000000000007.exr");
  EXPECT_EQ(expand_frame_path("a.$F16.exr", 7), "a.0000000000000007.exr");
  EXPECT_EQ(expand_frame_path("a." + std::string(16, '#') + ".exr", 7), "a.0000000000000007.exr");
  for (const std::string& token :
       {std::string("%017d"), std::string("%0999999999d"), std::string("%04294967297d"),
        std::string("%099999999999999999999999d"), std::string("$F17"), std::string("$F999999999"),
        std::string(17, '#'), std::string(100000, '@')}) {
    SCOPED_TRACE(token.substr(0, 30));
    for (const auto& call : std::vector<std::function<void()>>{
             [&] { (void)expand_frame_path("shot/a." + token + ".exr", 3); },
             [&] { (void)has_frame_token("shot/a." + token + ".exr"); }}) {
      std::string message;
      EXPECT_EQ(test::error_kind_of(call, &message), ErrorKind::BadInput);
      EXPECT_NE(message.find("frame tokens pad to at most 16"), std::string::npos) << message;
      EXPECT_NE(message.find(token.substr(0, 10)), std::string::npos) << message;
      EXPECT_LT(message.size(), 200u);
    }
  }
}

}  // namespace
}  // namespace crease
