// SPDX-License-Identifier: Apache-2.0
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/light_file.h"
#include "nodes/error.h"
#include "tests/expect_error.h"
#include "tests/test_support.h"

namespace crease {
namespace {

std::filesystem::path write(const test::TempDir& dir, const std::string& name,
                            const std::string& text) {
  std::filesystem::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

using test::expect_bad_input;

TEST(LightFile, ReadsDirectionsIntensitiesCommentsAndCommas) {
  test::TempDir dir;
  auto path = write(dir, "lights.txt",
                    "# photometric stereo rig\n"
                    "0 0 1\n"
                    "\n"
                    "  0.6, 0, 0.8   0.5,1,2  # a blue light\n"
                    "+0 -3 4\r\n"
                    "1e-20\t0\t0\n");
  auto lights = read_light_file(path);
  ASSERT_EQ(lights.size(), 4u);
  EXPECT_EQ(lights[0].direction, Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(lights[0].intensity, Eigen::Vector3f(1, 1, 1));
  EXPECT_NEAR(lights[1].direction.x(), 0.6f, 1e-7f);
  EXPECT_NEAR(lights[1].direction.z(), 0.8f, 1e-7f);
  EXPECT_EQ(lights[1].intensity, Eigen::Vector3f(0.5f, 1, 2));
  // Non-unit directions are normalised, even tiny ones.
  EXPECT_NEAR(lights[2].direction.y(), -0.6f, 1e-7f);
  EXPECT_NEAR(lights[2].direction.z(), 0.8f, 1e-7f);
  EXPECT_EQ(lights[3].direction, Eigen::Vector3f(1, 0, 0));
}

TEST(LightFile, ErrorsNameTheFileAndLine) {
  test::TempDir dir;
  auto bad = [&](const std::string& text, const std::string& needle) {
    auto path = write(dir, "lights.txt", text);
    expect_bad_input([&] { read_light_file(path); }, path.string() + needle);
  };
  bad("0 0 1\n0 0 1\n0 x 1\n", ":3: 'x' is not a number");
  bad("0 0 1\n\n# c\n0 0\n", ":4: 2 number(s)");
  bad("0 0 1 1 1\n", ":1: 5 number(s)");
  bad("0 0 1\nnan 0 1\n", ":2: 'nan' is not a finite number");
  bad("0 0 1\n0 inf 1\n", ":2: 'inf' is not a finite number");
  bad("0 0 1\n0 1 1e99\n", ":2: '1e99' is not a finite number");
  bad("0 0 1\n0 0 1\n0 0 0\n", ":3: the light (0, 0, 0) has no direction");
  bad("0 0 1 1 -1 1\n", ":1: the intensity (1, -1, 1) must be positive");
  bad("# nothing\n\n", ": holds no lights");
  bad("0 0 1\n1.5.2 0 1\n", ":2: '1.5.2' is not a number");
  expect_bad_input([&] { read_light_file(dir / "missing.txt"); },
                   (dir / "missing.txt").string() + ": no such file");
}

TEST(LightFile, IntensitiesFromTheirOwnFile) {
  test::TempDir dir;
  auto lights = read_light_file(write(dir, "dirs.txt", "0 0 1\n0 1 1\n0 -1 1\n"));
  read_light_intensities(write(dir, "rgb.txt", "1 2 3\n# dimmer\n0.5 0.5 0.5\n4,5,6\n"), lights);
  EXPECT_EQ(lights[0].intensity, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(lights[1].intensity, Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  EXPECT_EQ(lights[2].intensity, Eigen::Vector3f(4, 5, 6));

  auto short_file = write(dir, "short.txt", "1 1 1\n1 1 1\n");
  expect_bad_input([&] { read_light_intensities(short_file, lights); },
                   short_file.string() + ": 2 intensities for 3 lights");
  auto wide = write(dir, "wide.txt", "1 1 1\n1 1 1 1\n1 1 1\n");
  expect_bad_input([&] { read_light_intensities(wide, lights); },
                   wide.string() + ":2: 4 number(s)");
  auto zero = write(dir, "zero.txt", "1 1 1\n1 1 1\n1 0 1\n");
  expect_bad_input([&] { read_light_intensities(zero, lights); },
                   zero.string() + ":3: the intensity");
}

}  // namespace
}  // namespace crease
