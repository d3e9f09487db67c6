// SPDX-License-Identifier: Apache-2.0
// The `crease` command as users and scripts see it: exit codes, messages, what it writes and what
// it leaves behind. Runs the built program (CREASE_EXE) with posix_spawn, no shell.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "tests/cli_run.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::TempDir;

// ---------------------------------------------------------------------------------------------
// Running the program

using test::RunResult;

RunResult crease(const std::vector<std::string>& args) {
  return test::run_crease(args);
}

// ---------------------------------------------------------------------------------------------
// Inputs

// The names the test images carry: colour, alpha and a normal layer.
const std::vector<std::string> kChannels{"R", "G", "B", "A", "N.x", "N.y", "N.z"};
// A data window inside, and different from, the display window.
constexpr Rect kDisplay{0, 0, 100, 80};
constexpr Rect kData{10, 20, 74, 68};

// Distinct, exactly representable-in-half values per pixel and channel; A is 1.
float sample(int x, int y, int c) {
  if (c == 3) return 1.0f;
  return float((x * 7 + y * 13 + c * 29) % 256) / 256.0f + (c >= 4 ? -0.5f : 0.0f);
}

Image test_pixels(const Rect& data = kData, int channels = int(kChannels.size())) {
  Image image(data, channels);
  for (int y = data.y0; y < data.y1; ++y)
    for (int x = data.x0; x < data.x1; ++x)
      for (int c = 0; c < channels; ++c) image.at(x, y, c) = sample(x, y, c);
  return image;
}

ImageHeader test_header(const Rect& display = kDisplay,
                        std::vector<std::string> channels = kChannels) {
  ImageHeader header;
  header.format = "openexr";
  header.display_window = display;
  header.channel_names = std::move(channels);
  return header;  // no colour space: an untagged float EXR, taken as the working space ACEScg
}

void write_exr(const fs::path& path, const Image& pixels, const ImageHeader& header,
               const WriteOptions& options = {}) {
  AtomicOutput out(path, {});
  write_image(out, pixels, header, options);
}

/// The standard test input: R,G,B,A,N.x,N.y,N.z float, data window kData in display kDisplay.
fs::path write_test_input(const TempDir& dir, const std::string& name = "in.exr") {
  fs::path path = dir / name;
  write_exr(path, test_pixels(), test_header());
  return path;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::set<std::string> folder_entries(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    names.insert(entry.path().filename().string());
  return names;
}

bool has_temporary(const fs::path& folder) {
  for (const std::string& name : folder_entries(folder))
    if (name.find(".crease-tmp") != std::string::npos) return true;
  return false;
}

std::string metadata_string(const ImageHeader& header, const std::string& name) {
  for (const OIIO::ParamValue& p : header.metadata)
    if (p.name().string() == name) return p.get_string();
  return {};
}

// The IEC 61966-2-1 sRGB encoding of a linear value.
double srgb_encode(double v) {
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

// ACEScg (AP1) to linear Rec.709 with Bradford adaptation, as published (e.g. colour-science).
constexpr double kAp1ToRec709[3][3] = {{1.70505099, -0.62179212, -0.08325887},
                                       {-0.13025642, 1.14080474, -0.01054832},
                                       {-0.02400336, -0.12896898, 1.15297233}};

// ---------------------------------------------------------------------------------------------
// Usage

/// The first word of each line of a --help text's "Subcommands:" section.
std::vector<std::string> subcommands_in(const std::string& help) {
  std::istringstream lines(help);
  std::vector<std::string> subcommands;
  bool in_section = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_section = true;
      continue;
    }
    if (!in_section) continue;
    if (line.find_first_not_of(' ') == std::string::npos) break;
    std::istringstream words(line);
    std::string first;
    words >> first;
    subcommands.push_back(first);
  }
  return subcommands;
}

TEST(CliUsage, HelpListsExactlyTheSubcommands) {
  RunResult r = crease({"--help"});
  ASSERT_EQ(r.code, 0) << r;
  const std::vector<std::string> subcommands = subcommands_in(r.out);
  EXPECT_EQ(subcommands,
            (std::vector<std::string>{"info", "convert", "sfs", "diff", "apply", "blend", "solve",
                                      "markers", "triangulate", "fit", "bake", "render", "lookdev",
                                      "sample-capture", "run", "farm", "demo"}))
      << r;
  EXPECT_NE(r.out.find("--threads"), std::string::npos) << r;
  EXPECT_NE(r.out.find("--quiet"), std::string::npos) << r;
}

TEST(CliUsage, VersionPrintsNameAndVersion) {
  RunResult r = crease({"--version"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.out, "crease " CREASE_VERSION "\n") << r;
  // The version has the x.y.z form.
  std::string version = CREASE_VERSION;
  EXPECT_EQ(std::count(version.begin(), version.end(), '.'), 2) << version;
}

TEST(CliUsage, UnknownSubcommandOrOptionIsBadUsage) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"frobnicate"},
                                             {"--bogus"},
                                             {},
                                             {"info", "--bogus", "x.exr"},
                                             {"convert", "x.exr"},  // no -o
                                             {"--threads", "-3", "info", "x.exr"}}) {
    RunResult r = crease(args);
    std::string joined;
    for (const std::string& a : args) joined += a + " ";
    EXPECT_EQ(r.code, 2) << joined << "\n" << r;
    EXPECT_FALSE(r.err.empty()) << joined << "\n" << r;
  }
}

TEST(CliUsage, NumbersOutOfRangeSayWhatIsExpectedInOneLine) {
  // CLI11's own positive-number check printed its range up to the largest double (300 digits).
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--threads", "-3", "info", "x.exr"}, "--threads: must be 0 or more, got -3"},
           {{"render", "scene.json", "-o", "out.exr", "--spp", "0"},
            "--spp: must be 1 to 1048576, got 0"},
           {{"sfs", "photo.exr", "-o", "n.exr", "--gradient-sigma", "abc"},
            "--gradient-sigma: expected a number, got 'abc'"},
           // Beyond 1e5 the Gaussian's radius overflowed an int and the process crashed.
           {{"sfs", "photo.exr", "-o", "n.exr", "--gradient-sigma", "1e9"},
            "--gradient-sigma: must be 0 to 100, got 1e9"},
           // Stated maxima for what costs time per unit (passes, taps, samples).
           {{"render", "scene.json", "-o", "out.exr", "--spp", "1000000000"},
            "--spp: must be 1 to 1048576, got 1000000000"},
           {{"diff", "a.exr", "b.exr", "-o", "d.exr", "--highpass", "100000"},
            "--highpass: must be 0 to 2048, got 100000"},
           {{"bake", "n.exr", "--mesh", "m.obj", "--camera", "c.json", "-o", "uv.exr", "--size",
             "64", "--padding", "1000000"},
            "--padding: must be 0 to 4096, got 1000000"}}) {
    RunResult r = crease(args);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_NE(r.err.find(message), std::string::npos) << r;
    EXPECT_LT(r.err.size(), 200u) << r;
  }
}

TEST(CliUsage, EveryNumberOptionRefusesNanAndInfinity) {
  // CLI11 reads "nan" and "inf" as floats. Every option --help shows as FLOAT, in every command
  // and nested command, must refuse both before any work (exit 2, naming the option).
  std::vector<std::vector<std::string>> commands{{}};
  int checked = 0;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    std::vector<std::string> help_args = commands[i];
    help_args.push_back("--help");
    const RunResult help = crease(help_args);
    ASSERT_EQ(help.code, 0) << help;
    for (const std::string& sub : subcommands_in(help.out)) {
      commands.push_back(commands[i]);
      commands.back().push_back(sub);
    }
    std::istringstream lines(help.out);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream words(line);
      std::string names, type;
      if (!(words >> names >> type) || type.rfind("FLOAT", 0) != 0) continue;
      const std::string flag = names.substr(names.rfind(',') + 1);
      for (const char* value : {"nan", "inf"}) {
        std::vector<std::string> args = commands[i];
        args.insert(args.end(), {flag, value});
        const RunResult r = crease(args);
        EXPECT_EQ(r.code, 2) << r;
        EXPECT_NE(r.err.find(flag + ": expected a number, got '" + value + "'"), std::string::npos)
            << r;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 8);  // sfs, bake, solve, markers, apply, ... have some
}

// ---------------------------------------------------------------------------------------------
// info

TEST(CliInfo, TextShowsChannelsWindowsAndColourSpace) {
  TempDir dir;
  fs::path in = write_test_input(dir);
  RunResult r = crease({"info", in.string()});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.out.find(in.string()), std::string::npos) << r;
  EXPECT_NE(r.out.find("openexr"), std::string::npos) << r;
  EXPECT_NE(r.out.find("data window     64x48 at (10, 20)"), std::string::npos) << r;
  EXPECT_NE(r.out.find("display window  100x80 at (0, 0)"), std::string::npos) << r;
  EXPECT_NE(r.out.find("channels        7: R (float), G (float), B (float), A (float), "
                       "N.x (float), N.y (float), N.z (float)"),
            std::string::npos)
      << r;
  EXPECT_NE(r.out.find("colour space    ACEScg (not declared"), std::string::npos) << r;
  EXPECT_NE(r.out.find("storage         scanlines"), std::string::npos) << r;
}

TEST(CliInfo, JsonMatchesWhatWasWritten) {
  TempDir dir;
  fs::path in = write_test_input(dir);
  RunResult r = crease({"info", "--json", in.string()});
  ASSERT_EQ(r.code, 0) << r;
  nlohmann::json info = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(info.is_discarded()) << r;
  EXPECT_EQ(info["file"], in.string());
  ASSERT_EQ(info["subimages"].size(), 1u) << r;
  const nlohmann::json& part = info["subimages"][0];
  auto rect = [](const nlohmann::json& j) {
    return Rect{j.at("x0").get<int>(), j.at("y0").get<int>(), j.at("x1").get<int>(),
                j.at("y1").get<int>()};
  };
  EXPECT_EQ(rect(part["data_window"]), kData) << part.dump(2);
  EXPECT_EQ(rect(part["display_window"]), kDisplay) << part.dump(2);
  std::vector<std::string> names;
  for (const auto& c : part["channels"]) {
    names.push_back(c["name"].get<std::string>());
    EXPECT_EQ(c["type"], "float") << c.dump();
  }
  EXPECT_EQ(names, kChannels);
  EXPECT_EQ(part["colorspace"], "ACEScg");
  EXPECT_EQ(part["colorspace_declared"], "");
  EXPECT_TRUE(part["tiles"].is_null());
}

TEST(CliInfo, SeveralFilesGiveAJsonArray) {
  TempDir dir;
  fs::path a = write_test_input(dir, "a.exr"), b = write_test_input(dir, "b.exr");
  RunResult r = crease({"info", "--json", a.string(), b.string()});
  ASSERT_EQ(r.code, 0) << r;
  nlohmann::json info = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_TRUE(info.is_array()) << r;
  ASSERT_EQ(info.size(), 2u);
  EXPECT_EQ(info[0]["file"], a.string());
  EXPECT_EQ(info[1]["file"], b.string());
}

TEST(CliInfo, MissingFileIsBadInput) {
  TempDir dir;
  RunResult r = crease({"info", (dir / "nothing.exr").string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("nothing.exr: no such file"), std::string::npos) << r;
}

// ---------------------------------------------------------------------------------------------
// convert

TEST(CliConvert, ChannelsKeepsOnlyTheLayerWithEqualValues) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "n.exr";
  RunResult r = crease({"-q", "convert", in.string(), "-o", out.string(), "--channels", "N"});
  ASSERT_EQ(r.code, 0) << r;
  ImageFile file = read_image(out);
  EXPECT_EQ(file.header.channel_names, (std::vector<std::string>{"N.x", "N.y", "N.z"}));
  EXPECT_EQ(file.header.channel_types, std::vector<PixelType>(3, PixelType::Float));
  ASSERT_EQ(file.pixels.bounds(), kData);
  EXPECT_EQ(file.header.display_window, kDisplay);
  int mismatches = 0;
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x)
      for (int c = 0; c < 3; ++c) mismatches += file.pixels.at(x, y, c) != sample(x, y, 4 + c);
  EXPECT_EQ(mismatches, 0);

  // Exact names work the same way. EXR keeps its channels sorted by name (OpenEXR's channel list
  // is a map), so the file cannot keep the order asked for: check each channel by its name.
  fs::path out2 = dir / "zy.exr";
  r = crease({"-q", "convert", in.string(), "-o", out2.string(), "--channels", "N.z,N.y"});
  ASSERT_EQ(r.code, 0) << r;
  ImageFile zy = read_image(out2);
  ASSERT_EQ(zy.header.channel_names.size(), 2u);
  mismatches = 0;
  for (int c = 0; c < 2; ++c) {
    const std::string& name = zy.header.channel_names[c];
    int source = int(std::find(kChannels.begin(), kChannels.end(), name) - kChannels.begin());
    ASSERT_TRUE(name == "N.y" || name == "N.z") << name;
    for (int y = kData.y0; y < kData.y1; ++y)
      for (int x = kData.x0; x < kData.x1; ++x)
        mismatches += zy.pixels.at(x, y, c) != sample(x, y, source);
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(CliConvert, HalfStoresHalf) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "half.exr";
  RunResult r = crease({"-q", "convert", in.string(), "-o", out.string(), "--half"});
  ASSERT_EQ(r.code, 0) << r;
  std::vector<ImageHeader> headers = read_headers(out);
  ASSERT_EQ(headers.size(), 1u);
  EXPECT_EQ(headers[0].channel_types, std::vector<PixelType>(kChannels.size(), PixelType::Half));
  // The test values are multiples of 1/256 below 1: half holds them exactly.
  ImageFile file = read_image(out);
  EXPECT_EQ(file.pixels.at(20, 30, 1), sample(20, 30, 1));
  EXPECT_EQ(file.pixels.at(20, 30, 5), sample(20, 30, 5));
}

TEST(CliConvert, TileWritesTiles) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "tiled.exr";
  RunResult r = crease({"-q", "convert", in.string(), "-o", out.string(), "--tile", "32"});
  ASSERT_EQ(r.code, 0) << r;
  std::vector<ImageHeader> headers = read_headers(out);
  ASSERT_EQ(headers.size(), 1u);
  EXPECT_EQ(headers[0].tile_width, 32);
  EXPECT_EQ(headers[0].tile_height, 32);
  EXPECT_EQ(headers[0].data_window, kData);
  EXPECT_EQ(headers[0].display_window, kDisplay);
  ImageFile file = read_image(out);
  EXPECT_EQ(file.pixels.at(73, 67, 6), sample(73, 67, 6));

  RunResult info = crease({"info", out.string()});
  EXPECT_NE(info.out.find("storage         tiles 32x32"), std::string::npos) << info;
}

TEST(CliConvert, ToSrgbTextureEncodesUntaggedFloat) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "srgb.exr";
  RunResult r =
      crease({"-q", "convert", in.string(), "-o", out.string(), "--to", "sRGB - Texture"});
  ASSERT_EQ(r.code, 0) << r;
  ImageFile file = read_image(out);
  EXPECT_EQ(file.header.colorspace, "sRGB - Texture");
  ASSERT_EQ(file.pixels.bounds(), kData);
  ASSERT_EQ(file.pixels.channels(), int(kChannels.size()));
  double worst = 0;
  int layer_changed = 0, compared = 0, out_of_gamut = 0;
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      for (int c = 0; c < 3; ++c) {
        double linear = 0;
        for (int k = 0; k < 3; ++k) linear += kAp1ToRec709[c][k] * sample(x, y, k);
        float got = file.pixels.at(x, y, c);
        if (linear < 0) {
          // Outside Rec.709: the sRGB standard has no encoding for it; it must stay negative.
          ++out_of_gamut;
          EXPECT_LE(got, 0.0f) << x << "," << y << "," << c;
          continue;
        }
        ++compared;
        worst = std::max(worst, std::abs(got - srgb_encode(linear)));
      }
      // Alpha and the normal layer are not colour: copied as they are.
      for (int c = 3; c < int(kChannels.size()); ++c)
        layer_changed += file.pixels.at(x, y, c) != sample(x, y, c);
    }
  // The published matrix has 8 digits; OCIO computes its own from the primaries.
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(compared, 4 * out_of_gamut) << "the test image should be mostly inside Rec.709";
  EXPECT_EQ(layer_changed, 0);
}

TEST(CliConvert, ToSrgbTextureOnGreysIsTheSrgbCurve) {
  // Greys stay grey from ACEScg to Rec.709 (Bradford maps white to white): only the curve acts.
  TempDir dir;
  Rect data = Rect::from_size(256, 1);
  Image grey(data, 3);
  for (int x = 0; x < 256; ++x)
    for (int c = 0; c < 3; ++c) grey.at(x, 0, c) = float(std::pow(x / 255.0, 2.2) * 1.2);
  fs::path in = dir / "grey.exr", out = dir / "grey_srgb.exr";
  write_exr(in, grey, test_header(data, {"R", "G", "B"}));
  RunResult r =
      crease({"-q", "convert", in.string(), "-o", out.string(), "--to", "sRGB - Texture"});
  ASSERT_EQ(r.code, 0) << r;
  ImageFile file = read_image(out);
  double worst = 0;
  for (int x = 0; x < 256; ++x)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(file.pixels.at(x, 0, c) - srgb_encode(grey.at(x, 0, c))));
  EXPECT_LT(worst, 1e-4);
}

TEST(CliConvert, StampsSoftwareCommandAndKeepsTheDisplayWindow) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "out.exr";
  RunResult r = crease({"-q", "convert", in.string(), "-o", out.string(), "--compression", "piz"});
  ASSERT_EQ(r.code, 0) << r;
  std::vector<ImageHeader> headers = read_headers(out);
  ASSERT_EQ(headers.size(), 1u);
  const ImageHeader& h = headers[0];
  EXPECT_EQ(metadata_string(h, "Software"), "Crease " CREASE_VERSION);
  std::string command = metadata_string(h, "crease:command");
  EXPECT_NE(command.find("convert"), std::string::npos) << command;
  EXPECT_NE(command.find(out.string()), std::string::npos) << command;
  EXPECT_EQ(metadata_string(h, "compression"), "piz");
  EXPECT_EQ(h.display_window, kDisplay);
  EXPECT_EQ(h.data_window, kData);
  EXPECT_EQ(h.channel_names, kChannels);
  // Nothing but the output was added to the folder.
  EXPECT_EQ(folder_entries(dir.path()), (std::set<std::string>{"in.exr", "out.exr"}));
}

TEST(CliConvert, DisplayViewRecordsTheDisplayColourSpace) {
  TempDir dir;
  fs::path in = write_test_input(dir);
  struct Case {
    std::vector<std::string> args;
    std::string colorspace;
  };
  for (const Case& c :
       std::vector<Case>{{{"--display", "sRGB"}, "sRGB - Display"},
                         {{"--display", "Rec.709"}, "Rec.1886 Rec.709 - Display"},
                         {{"--display", "sRGB", "--view", "Un-tone-mapped"}, "sRGB - Display"}}) {
    fs::path out = dir / "display.exr";
    std::vector<std::string> args{"-q", "convert", in.string(), "-o", out.string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    RunResult r = crease(args);
    ASSERT_EQ(r.code, 0) << c.args.back() << "\n" << r;
    EXPECT_EQ(read_headers(out).at(0).colorspace, c.colorspace) << c.args.back();
    fs::remove(out);
  }
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--display", "NoSuchDisplay"}, {"--display", "sRGB", "--view", "NoSuchView"}}) {
    fs::path out = dir / "display.exr";
    std::vector<std::string> args{"-q", "convert", in.string(), "-o", out.string()};
    args.insert(args.end(), bad.begin(), bad.end());
    RunResult r = crease(args);
    EXPECT_EQ(r.code, 2) << bad.back() << "\n" << r;
    EXPECT_NE(r.err.find(bad.back()), std::string::npos) << r;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(has_temporary(dir.path()));
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit 2, a message naming the file and the problem, nothing left behind

// Runs a convert expected to fail as bad input, and checks the contract.
void expect_bad_input(const TempDir& dir, const std::vector<std::string>& args,
                      const std::string& file, const std::string& problem,
                      const fs::path& output_folder) {
  std::set<std::string> before = folder_entries(output_folder);
  RunResult r = crease(args);
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find(file), std::string::npos) << "stderr should name " << file << "\n" << r;
  EXPECT_NE(r.err.find(problem), std::string::npos) << "stderr should say " << problem << "\n" << r;
  EXPECT_EQ(folder_entries(output_folder), before) << "the output folder changed";
  EXPECT_FALSE(has_temporary(output_folder));
  EXPECT_FALSE(has_temporary(dir.path()));
}

TEST(CliBadInput, MissingInputFile) {
  TempDir dir;
  fs::path in = dir / "missing.exr", out = dir / "out.exr";
  expect_bad_input(dir, {"convert", in.string(), "-o", out.string()}, in.string(), "no such file",
                   dir.path());
}

// True when `text` is well-formed UTF-8 (no sequence cut short, no stray continuation byte).
bool valid_utf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const std::size_t length = byte < 0x80 ? 1 : byte >> 5 == 6 ? 2 : byte >> 4 == 14 ? 3 : 4;
    if (byte >= 0x80 && (byte >> 6) == 2) return false;
    if (i + length > text.size()) return false;
    for (std::size_t k = 1; k < length; ++k)
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 2) return false;
    i += length;
  }
  return true;
}

TEST(CliBadInput, AHugeValueIsCutInTheMessageKeepingItsEnds) {
  // A 100 KB file name (two-byte characters) was echoed whole. The message keeps its start and
  // its end ("…: no such file"), says how much it left out, and stays well-formed UTF-8.
  std::string name = "/tmp/start-";
  for (int i = 0; i < 50000; ++i) name += "\xc3\xa9";  // é
  name += "-end.exr";
  RunResult r = crease({"info", name});
  EXPECT_EQ(r.code, 2) << r.err.size();
  EXPECT_LT(r.err.size(), 4200u);
  EXPECT_NE(r.err.find("crease: error: /tmp/start-"), std::string::npos) << r.err.substr(0, 200);
  EXPECT_NE(r.err.find("-end.exr: no such file"), std::string::npos);
  EXPECT_NE(r.err.find(" bytes …]"), std::string::npos);
  EXPECT_TRUE(valid_utf8(r.err));
}

TEST(CliBadInput, TruncatedExr) {
  TempDir dir;
  fs::path in = dir / "truncated.exr", out = dir / "out.exr";
  Rect data = Rect::from_size(256, 256);
  write_exr(in, test_pixels(data), test_header(data));
  fs::resize_file(in, fs::file_size(in) / 2);
  expect_bad_input(dir, {"convert", in.string(), "-o", out.string()}, in.string(),
                   "truncated or corrupt", dir.path());
}

TEST(CliBadInput, TextFileNamedExr) {
  TempDir dir;
  fs::path in = dir / "notes.exr", out = dir / "out.exr";
  std::ofstream(in) << "these are notes, not pixels\n";
  expect_bad_input(dir, {"convert", in.string(), "-o", out.string()}, in.string(),
                   "not a readable image", dir.path());
  // info says the same.
  RunResult r = crease({"info", in.string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find(in.string() + ": not a readable image"), std::string::npos) << r;
}

TEST(CliBadInput, AbsentChannel) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "out.exr";
  expect_bad_input(dir, {"convert", in.string(), "-o", out.string(), "--channels", "N.w"},
                   in.string(), "no channel or layer named 'N.w'", dir.path());
  // The message lists what the file has.
  RunResult r = crease({"convert", in.string(), "-o", out.string(), "--channels", "N.w"});
  EXPECT_NE(r.err.find("N.x, N.y, N.z"), std::string::npos) << r;
}

TEST(CliBadInput, OutputFolderDoesNotExist) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "no_such_folder" / "out.exr";
  expect_bad_input(dir, {"convert", in.string(), "-o", out.string()}, out.string(),
                   "does not exist", dir.path());
  EXPECT_FALSE(fs::exists(dir / "no_such_folder"));
}

TEST(CliBadInput, OutputFolderIsAFile) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = in / "out.exr";  // "in.exr/out.exr"
  std::string before = file_bytes(in);
  expect_bad_input(dir, {"convert", in.string(), "-o", out.string()}, out.string(),
                   "is not a folder", dir.path());
  EXPECT_EQ(file_bytes(in), before);
}

TEST(CliBadInput, OutputFolderNotWritable) {
  if (::geteuid() == 0)
    GTEST_SKIP() << "running as root, for whom every folder is writable; "
                    "OutputFolderIsAFile covers an unwritable output path";
  TempDir dir;
  fs::path in = write_test_input(dir), locked = dir / "locked", out = locked / "out.exr";
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms(0555));
  expect_bad_input(dir, {"convert", in.string(), "-o", out.string()}, out.string(),
                   "is not writable", locked);
  fs::permissions(locked, fs::perms(0755));
}

TEST(CliBadInput, OutputIsTheInput) {
  TempDir dir;
  fs::path in = write_test_input(dir);
  std::string before = file_bytes(in);
  expect_bad_input(dir, {"convert", in.string(), "-o", in.string()}, in.string(), "is the input",
                   dir.path());
  EXPECT_EQ(file_bytes(in), before);

  // The same file by another spelling.
  fs::path dotted = dir.path() / "." / "in.exr";
  expect_bad_input(dir, {"convert", in.string(), "-o", dotted.string()}, dotted.string(),
                   "is the input", dir.path());
  EXPECT_EQ(file_bytes(in), before);
}

TEST(CliBadInput, OutputIsTheInputThroughASymlink) {
  TempDir dir;
  fs::path in = write_test_input(dir), link = dir / "link.exr";
  fs::create_symlink(in.filename(), link);
  std::string before = file_bytes(in);
  // Writing to the link would replace the input's name's target.
  expect_bad_input(dir, {"convert", in.string(), "-o", link.string()}, link.string(),
                   "is the input", dir.path());
  // Reading through the link and writing to the real name.
  expect_bad_input(dir, {"convert", link.string(), "-o", in.string()}, in.string(), "is the input",
                   dir.path());
  EXPECT_EQ(file_bytes(in), before);
  EXPECT_TRUE(fs::is_symlink(link));
}

// ---------------------------------------------------------------------------------------------
// Progress and threads

TEST(CliProgress, OneLinePerUnitOnANonTerminalAndNoneWhenQuiet) {
  TempDir dir;
  fs::path in = write_test_input(dir), out = dir / "out.exr";
  RunResult r = crease({"convert", in.string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(r.out, "");
  std::istringstream lines(r.err);
  std::vector<std::string> progress;
  for (std::string line; std::getline(lines, line);) progress.push_back(line);
  ASSERT_EQ(progress.size(), 3u) << r;
  for (std::size_t i = 0; i < progress.size(); ++i) {
    EXPECT_EQ(progress[i].rfind("convert " + std::to_string(i + 1) + "/3 ", 0), 0u) << progress[i];
    EXPECT_EQ(progress[i].find('\r'), std::string::npos) << "no bar redraws off a terminal";
    EXPECT_EQ(progress[i].find('\033'), std::string::npos) << "no escape codes off a terminal";
  }
  EXPECT_NE(progress[0].find(in.string()), std::string::npos) << progress[0];
  EXPECT_NE(progress[2].find(out.string()), std::string::npos) << progress[2];

  for (const std::vector<std::string>& quiet : std::vector<std::vector<std::string>>{
           {"--quiet", "convert", in.string(), "-o", out.string()},
           {"convert", "-q", in.string(), "-o", out.string()}}) {
    fs::remove(out);
    RunResult q = crease(quiet);
    ASSERT_EQ(q.code, 0) << q;
    EXPECT_EQ(q.err, "") << q;
    EXPECT_TRUE(fs::exists(out));
  }
}

TEST(CliThreads, OneAndTwoThreadsGiveTheSamePixels) {
  TempDir dir;
  Rect data{-3, 5, 509, 389};  // enough rows for TBB to split the work
  fs::path in = dir / "in.exr";
  write_exr(in, test_pixels(data), test_header(Rect::from_size(500, 400)));
  std::vector<Image> results;
  for (const char* threads : {"1", "2"}) {
    fs::path out = dir / (std::string("t") + threads + ".exr");
    RunResult r = crease({"--threads", threads, "-q", "convert", in.string(), "-o", out.string(),
                          "--display", "sRGB"});
    ASSERT_EQ(r.code, 0) << r;
    results.push_back(read_image(out).pixels);
  }
  ASSERT_EQ(results[0].bounds(), data);
  ASSERT_EQ(results[1].bounds(), data);
  ASSERT_EQ(results[0].channels(), results[1].channels());
  std::size_t bytes = std::size_t(data.area()) * std::size_t(results[0].channels()) * sizeof(float);
  EXPECT_EQ(std::memcmp(results[0].data(), results[1].data(), bytes), 0);
  // And the transform did something.
  EXPECT_NE(results[0].at(100, 100, 0), sample(100, 100, 0));
}

}  // namespace
}  // namespace crease
