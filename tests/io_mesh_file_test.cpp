// SPDX-License-Identifier: Apache-2.0
// OBJ meshes, LANDMARKS.json and the number text they share with the markers CSV. Truth: meshes
// built here and compared value for value after a round trip, hand-written files whose faces are
// known, and broken files, each of which must name the file and the line.
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/landmarks_file.h"
#include "io/mesh_file.h"
#include "io/number_text.h"
#include "nodes/error.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::TempDir;
using test::write_text;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The message of the BadInput error `fn` throws ("" and a failure when it throws none).
template <class Fn>
std::string bad_input_message(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error was thrown";
  return {};
}

void expect_same_mesh(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.uvs, b.uvs);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.face_sizes, b.face_sizes);
  EXPECT_EQ(a.position_indices, b.position_indices);
  EXPECT_EQ(a.uv_indices, b.uv_indices);
  EXPECT_EQ(a.normal_indices, b.normal_indices);
}

TEST(NumberText, ShortestFormReadsBackToTheSameBits) {
  std::mt19937_64 rng(3);
  int checked = 0;
  while (checked < 20000) {
    const double v = std::bit_cast<double>(rng());
    if (!std::isfinite(v)) continue;
    ++checked;
    const std::string text = format_number(v);
    const std::optional<double> back = parse_number(text);
    ASSERT_TRUE(back) << text;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(*back), std::bit_cast<std::uint64_t>(v)) << text;
  }
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(0.30000000000000004), "0.30000000000000004");
  EXPECT_EQ(parse_number("+1.5"), 1.5);
  EXPECT_EQ(parse_number("-2e3"), -2000.0);
  EXPECT_FALSE(parse_number(""));
  EXPECT_FALSE(parse_number("1x"));
  EXPECT_FALSE(parse_number(" 1"));
  EXPECT_FALSE(parse_number("+-1"));
}

TEST(MeshFile, RoundTripKeepsEveryValueAndPolygon) {
  TempDir dir;
  Mesh sphere = test::uv_sphere(1.0 / 3.0, 7, 11);  // triangles and quads, a UV seam
  for (Eigen::Vector3d& p : sphere.positions)
    p = p * std::acos(-1.0) + Eigen::Vector3d(1e-300, 0.1, -7e12);
  sphere.normals = {{0.30000000000000004, -0.0, 1}, {1e-17, 2, 3}};
  sphere.normal_indices.resize(std::size_t(sphere.corner_count()));
  for (std::size_t c = 0; c < sphere.normal_indices.size(); ++c)
    sphere.normal_indices[c] = int(c % 2);
  const fs::path path = dir / "sphere.obj";
  {
    AtomicOutput out(path, {});
    write_mesh_file(out, sphere);
  }
  expect_same_mesh(read_mesh_file(path), sphere);

  // Without UVs (v//vn) and without anything but positions (v).
  Mesh no_uvs = sphere;
  no_uvs.uvs.clear();
  no_uvs.uv_indices.clear();
  {
    AtomicOutput out(path, {});
    write_mesh_file(out, no_uvs);
  }
  EXPECT_NE(read_text(path).find("//"), std::string::npos);
  expect_same_mesh(read_mesh_file(path), no_uvs);
  Mesh plain = no_uvs;
  plain.normals.clear();
  plain.normal_indices.clear();
  {
    AtomicOutput out(path, {});
    write_mesh_file(out, plain);
  }
  expect_same_mesh(read_mesh_file(path), plain);
}

TEST(MeshFile, WritingAnInconsistentMeshIsAProcessingError) {
  TempDir dir;
  Mesh m = test::uv_sphere(1, 4, 4);
  m.position_indices[3] = 1000;
  AtomicOutput out(dir / "bad.obj", {});
  try {
    write_mesh_file(out, m);
    ADD_FAILURE() << "written";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Processing);
  }
}

TEST(MeshFile, ReadsEveryCornerFormNegativeIndicesAndMergesObjectsAndGroups) {
  TempDir dir;
  const fs::path path = write_text(dir / "forms.obj",
                                   "# corner forms\r\n"
                                   "mtllib missing.mtl\r\n"
                                   "o first\r\n"
                                   "v 0 0 0\r\n"
                                   "v 1 0 0 1\r\n"            // with w
                                   "v 1 1 0 0.5 0.5 0.5\r\n"  // with a colour
                                   "  v\t0 1 0\r\n"
                                   "vt 0 0\r\n"
                                   "vt 1 0 0\r\n"
                                   "vt 1 1\r\n"
                                   "vt 0 1\r\n"
                                   "vn 0 0 1\r\n"
                                   "g a\r\n"
                                   "usemtl skin\r\n"
                                   "f 1/1/1 2/2/1 3/3/1 4/4/1\r\n"
                                   "g b\r\n"
                                   "s 1\r\n"
                                   "f -4/-4/-1 -2/-2/-1 -1/-1/-1\r\n"
                                   "l 1 2\r\n"
                                   "o second\r\n"
                                   "v 2 0 0.5\r\n"
                                   "f 2/2/1 5/2/1 3/3/1\r\n");
  const Mesh m = read_mesh_file(path);
  EXPECT_EQ(m.positions, (std::vector<Eigen::Vector3d>{
                             {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0.5}}));
  EXPECT_EQ(m.uvs, (std::vector<Eigen::Vector2d>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_EQ(m.normals, (std::vector<Eigen::Vector3d>{{0, 0, 1}}));
  EXPECT_EQ(m.face_sizes, (std::vector<int>{4, 3, 3}));
  EXPECT_EQ(m.position_indices, (std::vector<int>{0, 1, 2, 3, 0, 2, 3, 1, 4, 2}));
  EXPECT_EQ(m.uv_indices, (std::vector<int>{0, 1, 2, 3, 0, 2, 3, 1, 1, 2}));
  EXPECT_EQ(m.normal_indices, std::vector<int>(10, 0));

  const Mesh vn = read_mesh_file(
      write_text(dir / "vn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n"));
  EXPECT_FALSE(vn.has_uvs());
  EXPECT_EQ(vn.normal_indices, std::vector<int>(3, 0));
  const Mesh plain =
      read_mesh_file(write_text(dir / "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3"));
  EXPECT_FALSE(plain.has_uvs());
  EXPECT_FALSE(plain.has_normals());
  EXPECT_EQ(plain.position_indices, (std::vector<int>{0, 1, 2}));
}

struct BrokenObj {
  std::string text;
  std::string where;    ///< "LINE:" expected after the file name
  std::string problem;  ///< a phrase of the message
};

TEST(MeshFile, BrokenFilesNameTheFileAndTheLine) {
  TempDir dir;
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string vt3 = "vt 0 0\nvt 1 0\nvt 0 1\n";
  const std::vector<BrokenObj> cases{
      {"v 0 0 0\nv 1 2\n",
       "2:", "a vertex (v) needs x y z (then optionally w, or r g b); this one has 2 numbers"},
      {v3 + vt3 + "f 1/1 2/2 3/", "7:", "'3/' is not a corner"},
      {v3 + "f 1 2\n", "4:", "at least 3 corners; this one has 2"},
      {v3 + "f 1 2 9\nf 1 2 3\n",
       "4:", "the vertex index 9 is out of range: the file defines 3 vertices (v)"},
      {v3 + vt3 + "f 1/1 2/2 3/7\n", "7:", "the texture coordinate index 7 is out of range"},
      {v3 + "vn 0 0 1\nf 1//1 2//1 3//2\n",
       "5:", "the normal index 2 is out of range: the file defines 1 normal (vn)"},
      {v3 + "f -1 -2 -4\n", "4:", "the vertex index -4 reaches before the first vertex"},
      {"v 0 0 0\nv 0 abc 0\n", "2:", "'abc' is not a number"},
      {"v 0 0 0\nv nan 0 0\n", "2:", "'nan' is not a finite number"},
      {"vt 0.5\n", "1:", "needs u and v"},
      {"vn 0 1\n", "1:", "a normal (vn) needs x y z"},
      {v3 + "f 0 1 2\n", "4:", "index 0; OBJ counts from 1"},
      {v3 + vt3 + "f 1/1 2 3/3\n", "7:", "different forms"},
      {v3 + vt3 + "f 1/1 2/2 3/3\nf 1 2 3\n",
       "8:", "no texture coordinates but the first face (line 7)"},
      {v3 + vt3 + "f 1/1/ 2/2/ 3/3/\n", "7:", "'1/1/' is not a corner"},
      {v3 + "f 1/2/3/4 2 3\n", "4:", "more than three indices"},
  };
  for (const BrokenObj& c : cases) {
    const fs::path path = write_text(dir / "broken.obj", c.text);
    const std::string message = bad_input_message([&] { read_mesh_file(path); });
    EXPECT_NE(message.find(path.string() + ":" + c.where + " "), std::string::npos)
        << c.text << "\n"
        << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << c.text << "\n" << message;
  }
  const fs::path empty = write_text(dir / "empty.obj", v3);
  EXPECT_NE(
      bad_input_message([&] { read_mesh_file(empty); }).find(empty.string() + ": holds no faces"),
      std::string::npos);
  EXPECT_NE(bad_input_message([&] {
              read_mesh_file(dir / "absent.obj");
            }).find("absent.obj: no such file"),
            std::string::npos);
}

TEST(MeshFile, TruncatedFilesNameTheLineWhereTheyStop) {
  TempDir dir;
  const fs::path whole = dir / "whole.obj";
  {
    AtomicOutput out(whole, {});
    write_mesh_file(out, test::uv_sphere(1, 6, 8));
  }
  const std::string text = read_text(whole);
  auto line_of = [&](std::size_t offset) {
    return std::to_string(1 + std::count(text.begin(), text.begin() + long(offset), '\n'));
  };
  // Cut a face line after its first corner and a half, and a vertex line after two numbers.
  const std::size_t face = text.rfind("\nf ") + 1;
  const std::size_t cut_face = text.find('/', text.find(' ', face + 2) + 1) + 1;
  const std::size_t vertex = text.find("\nv ", 40) + 1;
  const std::size_t cut_vertex = text.find(' ', text.find(' ', vertex + 2) + 1);
  for (std::size_t cut : {cut_face, cut_vertex}) {
    const fs::path path = write_text(dir / "cut.obj", text.substr(0, cut));
    const std::string message = bad_input_message([&] { read_mesh_file(path); });
    EXPECT_NE(message.find(path.string() + ":" + line_of(cut) + ": "), std::string::npos)
        << message << "\n(cut at line " << line_of(cut) << ")";
  }
}

TEST(LandmarksFile, ReadsNamesAndVerticesSortedByName) {
  TempDir dir;
  const fs::path path =
      write_text(dir / "landmarks.json", R"({"nose_tip": 12, "chin": 0, "brow_l": 7})");
  const std::vector<Landmark> l = read_landmarks_file(path, 13, "face.obj");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].name, "brow_l");
  EXPECT_EQ(l[0].vertex, 7);
  EXPECT_EQ(l[1].name, "chin");
  EXPECT_EQ(l[1].vertex, 0);
  EXPECT_EQ(l[2].name, "nose_tip");
  EXPECT_EQ(l[2].vertex, 12);
}

TEST(LandmarksFile, ErrorsNameTheFileAndTheLandmark) {
  TempDir dir;
  struct Case {
    std::string json, expected;
  };
  for (const Case& c : std::vector<Case>{
           {R"([1, 2])", "landmarks.json: the document: expected an object"},
           {R"({})", "landmarks.json: the document: names no landmarks"},
           {R"({"chin": 1.5})",
            "landmarks.json: chin: expected a vertex index (a whole number ≥ 0), got 1.5"},
           {R"({"chin": -1})", "landmarks.json: chin: expected a vertex index"},
           {R"({"chin": "3"})", "landmarks.json: chin: expected a number"},
           {R"({"chin": 10})",
            "landmarks.json: chin: vertex 10 is out of range: face.obj has 10 vertices (0 to 9)"},
           {R"({"chin": 1e30})", "landmarks.json: chin: vertex 1e+30 is out of range"},
           {R"({"a": 4, "b": 4})", "landmarks.json: b: vertex 4 is also the landmark \"a\""},
           {R"({"a": 4, "a": 5})", "landmarks.json: the document: the key \"a\" appears twice"},
           {"{\n \"a\": 4,\n}", "landmarks.json:3:1: not valid JSON"},
       }) {
    const fs::path path = write_text(dir / "landmarks.json", c.json);
    const std::string message =
        bad_input_message([&] { read_landmarks_file(path, 10, "face.obj"); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.json << "\n" << message;
  }
}

}  // namespace
}  // namespace crease
