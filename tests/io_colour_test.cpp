// SPDX-License-Identifier: Apache-2.0
// ColourConfig and convert_colour against colour science computed here, independently of OCIO:
// the IEC 61966-2-1 sRGB curve and RGB<->XYZ matrices derived from chromaticities with a Bradford
// chromatic adaptation.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "io/colour.h"
#include "io/colour_program.h"
#include "io/image_file.h"
#include "nodes/error.h"
#include "nodes/image/image.h"
#include "tests/expect_error.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// ---------------------------------------------------------------------------------------------
// Independent colour science

double srgb_decode(double v) {  // IEC 61966-2-1, encoded -> linear
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}
double srgb_encode(double l) {  // linear -> encoded
  return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

struct Chromaticities {
  double rx, ry, gx, gy, bx, by, wx, wy;
};
constexpr Chromaticities kAP1{0.713, 0.293, 0.165, 0.830, 0.128, 0.044, 0.32168, 0.33767};
constexpr Chromaticities kAP0{0.7347, 0.2653, 0.0, 1.0, 0.0001, -0.0770, 0.32168, 0.33767};
constexpr Chromaticities kRec709{0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290};

Vector3d xy_to_XYZ(double x, double y) {
  return {x / y, 1.0, (1.0 - x - y) / y};
}

// RGB -> XYZ: the primaries' XYZ (Y = 1) as columns, scaled so RGB (1,1,1) is the white (Y = 1).
Matrix3d rgb_to_xyz(const Chromaticities& c) {
  Matrix3d p;
  p.col(0) = xy_to_XYZ(c.rx, c.ry);
  p.col(1) = xy_to_XYZ(c.gx, c.gy);
  p.col(2) = xy_to_XYZ(c.bx, c.by);
  Vector3d s = p.inverse() * xy_to_XYZ(c.wx, c.wy);
  return p * s.asDiagonal();
}

// Bradford chromatic adaptation of XYZ from one white to another.
Matrix3d bradford(double from_x, double from_y, double to_x, double to_y) {
  Matrix3d m;
  m << 0.8951, 0.2664, -0.1614, -0.7502, 1.7135, 0.0367, 0.0389, -0.0685, 1.0296;
  Vector3d from = m * xy_to_XYZ(from_x, from_y), to = m * xy_to_XYZ(to_x, to_y);
  return m.inverse() * to.cwiseQuotient(from).asDiagonal() * m;
}

// ACEScg (AP1, ACES white) -> linear Rec.709 (D65).
Matrix3d ap1_to_rec709() {
  return rgb_to_xyz(kRec709).inverse() * bradford(kAP1.wx, kAP1.wy, kRec709.wx, kRec709.wy) *
         rgb_to_xyz(kAP1);
}
// ACES2065-1 (AP0) -> XYZ with a D65 white (Bradford).
Matrix3d ap0_to_xyz_d65() {
  return bradford(kAP0.wx, kAP0.wy, kRec709.wx, kRec709.wy) * rgb_to_xyz(kAP0);
}

// ---------------------------------------------------------------------------------------------
// helpers

const ColourConfig& config() {
  static std::shared_ptr<const ColourConfig> c =
      ColourConfig::from_file(CREASE_SOURCE_DIR "/ocio_config/config.ocio");
  return *c;
}

using test::contains;
using test::error_of;

// A one-row image of the given RGB(A...) pixels.
Image row_of(const std::vector<std::vector<float>>& pixels) {
  Image image(Rect::from_size(int(pixels.size()), 1), int(pixels[0].size()));
  for (std::size_t x = 0; x < pixels.size(); ++x)
    for (std::size_t c = 0; c < pixels[x].size(); ++c) image.at(int(x), 0, int(c)) = pixels[x][c];
  return image;
}

Image convert(const Image& src, const std::string& from, const std::string& to,
              int alpha_channel = -1, const std::string& view = {}) {
  Image dst(src.bounds(), src.channels(), -999.0f);
  convert_colour(config(), dst, src, src.bounds(), {from, to, view, alpha_channel});
  return dst;
}

Vector3d rgb_at(const Image& image, int x, int y = 0) {
  return {image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)};
}

double relative_error(const Vector3d& got, const Vector3d& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-3);
}

// Linear Rec.709 colours inside the Rec.709 gamut, as ACEScg.
std::vector<std::vector<float>> in_gamut_acescg() {
  const std::vector<Vector3d> rec709 = {
      {0.18, 0.18, 0.18}, {1, 1, 1},         {0, 0, 0},
      {1, 0, 0},          {0, 1, 0},         {0, 0, 1},
      {0.9, 0.6, 0.3},    {0.02, 0.5, 0.97}, {0.001, 0.002, 0.0005},
      {0.35, 0.12, 0.7},  {0.75, 0.75, 0.05}};
  Matrix3d to_ap1 = ap1_to_rec709().inverse();
  std::vector<std::vector<float>> out;
  for (const Vector3d& c : rec709) {
    Vector3d a = to_ap1 * c;
    out.push_back({float(a[0]), float(a[1]), float(a[2])});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The independent maths agrees with published values (so the references are right themselves).

TEST(ColourScience, DerivedMatricesMatchPublishedOnes) {
  // AP1 -> XYZ from the ACEScg specification (S-2014-004).
  Matrix3d published;
  published << 0.6624541811, 0.1340042065, 0.1561876870, 0.2722287168, 0.6740817658, 0.0536895174,
      -0.0055746495, 0.0040607335, 1.0103391003;
  EXPECT_LT((rgb_to_xyz(kAP1) - published).cwiseAbs().maxCoeff(), 1e-6);
  // Rec.709 -> XYZ (IEC 61966-2-1 rounds to 4 digits).
  Matrix3d srgb;
  srgb << 0.4124, 0.3576, 0.1805, 0.2126, 0.7152, 0.0722, 0.0193, 0.1192, 0.9505;
  EXPECT_LT((rgb_to_xyz(kRec709) - srgb).cwiseAbs().maxCoeff(), 1e-4);
  // ACEScg -> linear Rec.709 (Bradford), first row as widely published.
  Matrix3d m = ap1_to_rec709();
  EXPECT_NEAR(m(0, 0), 1.70505, 1e-4);
  EXPECT_NEAR(m(0, 1), -0.62179, 1e-4);
  EXPECT_NEAR(m(0, 2), -0.08326, 1e-4);
  // White maps to white.
  EXPECT_LT((m * Vector3d(1, 1, 1) - Vector3d(1, 1, 1)).cwiseAbs().maxCoeff(), 1e-12);
  // Encode undoes decode (to the standard's own 3e-8 discontinuity at the break).
  for (double v : {0.0, 0.01, 0.04045, 0.2, 0.5, 1.0})
    EXPECT_NEAR(srgb_encode(srgb_decode(v)), v, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// Config

TEST(ColourConfig, LoadsTheShippedConfig) {
  EXPECT_EQ(config().working_space(), "ACEScg");
  EXPECT_EQ(config().data_space(), "Raw");
  std::vector<std::string> spaces = config().colour_spaces();
  for (const char* name : {"ACES2065-1", "ACEScg", "Linear Rec.709 (sRGB)", "sRGB - Texture", "Raw",
                           "sRGB - Display", "CIE-XYZ-D65"})
    EXPECT_NE(std::find(spaces.begin(), spaces.end(), name), spaces.end()) << name;
  EXPECT_EQ(config().displays(), (std::vector<std::string>{"sRGB", "Rec.709"}));
  EXPECT_EQ(config().views("sRGB"),
            (std::vector<std::string>{"ACES 1.0 - SDR Video", "Un-tone-mapped", "Raw"}));
}

TEST(ColourConfig, ResolvesAliasesAndRoles) {
  EXPECT_EQ(config().resolve("acescg"), "ACEScg");
  EXPECT_EQ(config().resolve("lin_ap1"), "ACEScg");
  EXPECT_EQ(config().resolve("ACEScg"), "ACEScg");
  EXPECT_EQ(config().resolve("lin_rec709"), "Linear Rec.709 (sRGB)");
  EXPECT_EQ(config().resolve("sRGB"), "sRGB - Texture");
  EXPECT_EQ(config().resolve("srgb_tx"), "sRGB - Texture");
  EXPECT_EQ(config().resolve("raw"), "Raw");
  EXPECT_EQ(config().resolve("aces2065_1"), "ACES2065-1");
  EXPECT_EQ(config().resolve("scene_linear"), "ACEScg");
  EXPECT_EQ(config().resolve("data"), "Raw");
  EXPECT_EQ(config().resolve("color_picking"), "sRGB - Texture");
  EXPECT_TRUE(config().is_data("raw"));
  EXPECT_TRUE(config().is_data("non-color"));
  EXPECT_FALSE(config().is_data("ACEScg"));
  EXPECT_FALSE(config().is_data("sRGB"));
}

TEST(ColourConfig, UnknownNameListsKnownSpaces) {
  auto e = error_of([] { config().resolve("Rec.2020 linear"); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->kind(), ErrorKind::BadInput);
  for (const char* word : {"Rec.2020 linear", "ACEScg", "sRGB - Texture", "Raw", "ACES2065-1"})
    EXPECT_TRUE(contains(e->what(), word)) << word << ": " << e->what();
  EXPECT_EQ(error_of([] { config().is_data("nope"); })->kind(), ErrorKind::BadInput);
}

TEST(ColourConfig, InvalidOrMissingConfigFileIsBadInput) {
  test::TempDir dir;
  std::FILE* f = std::fopen((dir / "bad.ocio").c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("ocio_profile_version: 2.1\nroles: {scene_linear: NoSuchSpace}\ncolorspaces: [\n", f);
  std::fclose(f);
  for (const fs::path& path : {dir / "bad.ocio", dir / "missing.ocio"}) {
    auto e = error_of([&] { ColourConfig::from_file(path); });
    ASSERT_TRUE(e.has_value()) << path;
    EXPECT_EQ(e->kind(), ErrorKind::BadInput);
    EXPECT_TRUE(contains(e->what(), path.string())) << e->what();
  }
}

// ---------------------------------------------------------------------------------------------
// Input colour space defaults

ImageHeader header_of(PixelType type, std::string colorspace = {}) {
  ImageHeader h;
  h.format = "openexr";
  h.channel_names = {"R", "G", "B"};
  h.channel_types = {type, type, type};
  h.colorspace = std::move(colorspace);
  return h;
}

TEST(InputColourspace, Defaults) {
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::Float), "photo.exr"), "ACEScg");
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::Half), "photo.exr"), "ACEScg");
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::UInt8), "photo.exr"),
            "sRGB - Texture");
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::UInt16), "photo.exr"),
            "sRGB - Texture");
  // The file's declaration, in any name the config knows, beats the default.
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::Float, "lin_rec709"), "photo.exr"),
            "Linear Rec.709 (sRGB)");
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::UInt8, "raw"), "photo.exr"), "Raw");
  // The override beats both.
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::Float, "ACEScg"), "photo.exr", "sRGB"),
            "sRGB - Texture");
  EXPECT_EQ(input_colourspace(config(), header_of(PixelType::UInt8), "photo.exr", "acescg"),
            "ACEScg");
  EXPECT_EQ(error_of([] {
              input_colourspace(config(), header_of(PixelType::Float), "photo.exr", "XYZ?");
            })->kind(),
            ErrorKind::BadInput);
  // A declaration the configuration does not know names the file; the override still wins.
  const auto unknown = error_of(
      [] { input_colourspace(config(), header_of(PixelType::Float, "NotASpace"), "shot.exr"); });
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->kind(), ErrorKind::BadInput);
  EXPECT_NE(std::string(unknown->what()).find("shot.exr"), std::string::npos) << unknown->what();
  EXPECT_NE(std::string(unknown->what()).find("'NotASpace'"), std::string::npos);
  EXPECT_EQ(
      input_colourspace(config(), header_of(PixelType::Float, "NotASpace"), "shot.exr", "acescg"),
      "ACEScg");
}

// Files as OpenImageIO labels them: every EXR "Linear", every Radiance HDR "linear", every PNG
// "sRGB", every Netpbm file "Rec709". The labels it puts on every file of a format declare
// nothing, so the defaults apply.
TEST(InputColourspace, FilesWrittenByOtherTools) {
  test::TempDir dir;
  struct Case {
    const char* name;
    OIIO::TypeDesc type;
    const char* expected;
  };
  for (const Case& c : {Case{"plain.exr", OIIO::TypeDesc::HALF, "ACEScg"},
                        Case{"plain.hdr", OIIO::TypeDesc::FLOAT, "ACEScg"},
                        Case{"plain.png", OIIO::TypeDesc::UINT8, "sRGB - Texture"},
                        Case{"plain16.png", OIIO::TypeDesc::UINT16, "sRGB - Texture"},
                        Case{"plain.tif", OIIO::TypeDesc::FLOAT, "ACEScg"},
                        Case{"plain.ppm", OIIO::TypeDesc::UINT8, "sRGB - Texture"},
                        Case{"plain16.ppm", OIIO::TypeDesc::UINT16, "sRGB - Texture"}}) {
    const fs::path path = dir / c.name;
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out) << c.name;
    OIIO::ImageSpec spec(4, 4, 3, c.type);
    std::vector<float> pixels(48, 0.25f);
    ASSERT_TRUE(out->open(path.string(), spec)) << c.name;
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << c.name;
    ASSERT_TRUE(out->close());
    std::optional<std::string> got;
    auto e =
        error_of([&] { got = input_colourspace(config(), read_headers(path)[0], path.string()); });
    EXPECT_FALSE(e.has_value()) << c.name << ": " << e->what();
    if (got) {
      EXPECT_EQ(*got, c.expected) << c.name;
    }
  }
}

// OpenImageIO 2.4 reads PFM but does not write it: the file by hand (a colour PFM: "PF", width
// and height, a negative scale for little-endian floats, rows bottom to top).
TEST(InputColourspace, PortableFloatMapIsFloat) {
  test::TempDir dir;
  const fs::path path = dir / "plain.pfm";
  {
    std::ofstream out(path, std::ios::binary);
    out << "PF\n4 4\n-1.0\n";
    const std::vector<float> pixels(48, 0.25f);
    out.write(reinterpret_cast<const char*>(pixels.data()), std::streamsize(48 * sizeof(float)));
  }
  const std::vector<ImageHeader> headers = read_headers(path);
  ASSERT_EQ(headers.size(), 1u);
  EXPECT_EQ(headers[0].format, "pnm");
  EXPECT_EQ(input_colourspace(config(), headers[0], path.string()), "ACEScg");
}

// ---------------------------------------------------------------------------------------------
// Conversions against the independent maths

TEST(ConvertColour, SrgbTextureToLinearRec709IsTheIecCurve) {
  const int n = 1301;  // -0.05 ... 1.25 in steps of 0.001
  Image ramp(Rect::from_size(n, 1), 3);
  for (int x = 0; x < n; ++x)
    for (int c = 0; c < 3; ++c) ramp.at(x, 0, c) = float(-0.05 + 0.001 * x);
  Image lin = convert(ramp, "sRGB - Texture", "Linear Rec.709 (sRGB)");
  double worst = 0;
  for (int x = 0; x < n; ++x)
    for (int c = 0; c < 3; ++c) {
      double want = srgb_decode(ramp.at(x, 0, c)), got = lin.at(x, 0, c);
      double error = std::abs(got - want) / std::max(1.0, std::abs(want));
      worst = std::max(worst, error);
      ASSERT_LE(error, 1e-5) << "encoded " << ramp.at(x, 0, c) << ": " << got << " vs " << want;
    }
  RecordProperty("max_error", std::to_string(worst));
  std::printf("sRGB - Texture -> Linear Rec.709: max error %.3g\n", worst);
  // And back again.
  Image back = convert(lin, "Linear Rec.709 (sRGB)", "sRGB - Texture");
  for (int x = 0; x < n; ++x) ASSERT_NEAR(back.at(x, 0, 1), ramp.at(x, 0, 1), 1e-5) << x;
}

TEST(ConvertColour, AcescgToLinearRec709IsTheBradfordMatrix) {
  std::vector<std::vector<float>> colours = {
      {1, 1, 1},          {0.18f, 0.18f, 0.18f}, {1, 0, 0},          {0, 1, 0},           {0, 0, 1},
      {0.5f, 0.2f, 0.1f}, {0.05f, 0.4f, 0.9f},   {4.0f, 2.5f, 0.3f}, {0.01f, 0.0f, 0.02f}};
  Image src = row_of(colours);
  Image dst = convert(src, "ACEScg", "Linear Rec.709 (sRGB)");
  Matrix3d m = ap1_to_rec709();
  double worst = 0;
  for (int x = 0; x < src.bounds().width(); ++x) {
    Vector3d want = m * rgb_at(src, x), got = rgb_at(dst, x);
    double error = relative_error(got, want);
    worst = std::max(worst, error);
    EXPECT_LE(error, 1e-4) << "colour " << x << ": got " << got.transpose() << ", want "
                           << want.transpose();
  }
  RecordProperty("max_relative_error", std::to_string(worst));
  std::printf("ACEScg -> Linear Rec.709: max relative error %.3g\n", worst);
}

TEST(ConvertColour, AcescgToSrgbTextureIsMatrixThenCurve) {
  Image src = row_of(in_gamut_acescg());
  Image dst = convert(src, "acescg", "sRGB");  // aliases work as well as names
  Matrix3d m = ap1_to_rec709();
  for (int x = 0; x < src.bounds().width(); ++x) {
    Vector3d lin = m * rgb_at(src, x);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(dst.at(x, 0, c), srgb_encode(lin[c]), 2e-5) << x;
  }
}

TEST(ConvertColour, AcescgSrgbTextureRoundTrip) {
  Image src = row_of(in_gamut_acescg());
  Image back = convert(convert(src, "ACEScg", "sRGB - Texture"), "sRGB - Texture", "ACEScg");
  for (int x = 0; x < src.bounds().width(); ++x)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(back.at(x, 0, c), src.at(x, 0, c), 1e-5) << "colour " << x << " channel " << c;
}

TEST(ConvertColour, DataIsABitExactCopy) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  Image src = row_of({{-0.0f, nan, inf, 0.5f},
                      {-inf, 1e-42f, -3.25f, 0.0f},
                      {0.7071f, -0.7071f, 0.0f, 1.0f},
                      {1e30f, 0.1f, 0.2f, 0.3f}});
  const std::size_t bytes = 4 * 4 * sizeof(float);
  for (const auto& [from, to] :
       {std::pair{"Raw", "ACEScg"}, std::pair{"ACEScg", "raw"},
        std::pair{"non-color", "sRGB - Texture"}, std::pair{"ACEScg", "ACEScg"}}) {
    Image dst = convert(src, from, to, 3);
    EXPECT_EQ(std::memcmp(dst.data(), src.data(), bytes), 0) << from << " -> " << to;
  }
  // A display view of data is data too.
  Image shown = convert(src, "Raw", "sRGB", -1, "Un-tone-mapped");
  EXPECT_EQ(std::memcmp(shown.data(), src.data(), bytes), 0);
}

TEST(ConvertColour, PremultipliedAlphaIsUnpremultipliedAroundTheTransform) {
  // Premultiplied ACEScg RGBA with alpha 0.5, 0.25, 1 and 0; a non-linear transform (the sRGB
  // curve) is where unpremultiplying matters.
  std::vector<std::vector<float>> straight = in_gamut_acescg();
  std::vector<std::vector<float>> premultiplied;
  const float alphas[] = {0.5f, 0.25f, 1.0f, 0.5f, 0.5f, 0.5f, 0.125f, 0.5f, 0.5f, 0.5f, 0.5f};
  for (std::size_t i = 0; i < straight.size(); ++i) {
    float a = alphas[i];
    premultiplied.push_back({straight[i][0] * a, straight[i][1] * a, straight[i][2] * a, a});
  }
  premultiplied.push_back({0.0f, 0.0f, 0.0f, 0.0f});  // fully transparent stays black
  Image src = row_of(premultiplied);
  Image dst = convert(src, "ACEScg", "sRGB - Texture", 3);
  Matrix3d m = ap1_to_rec709();
  for (std::size_t x = 0; x < straight.size(); ++x) {
    double a = alphas[x];
    Vector3d lin = m * Vector3d(straight[x][0], straight[x][1], straight[x][2]);
    for (int c = 0; c < 3; ++c) {
      double want = srgb_encode(lin[c]) * a;  // unpremultiply, transform, premultiply
      EXPECT_NEAR(dst.at(int(x), 0, c), want, 2e-5) << x << "," << c;
      if (a != 1.0 && lin[c] > 0.01) {
        // Transforming the premultiplied values directly would be visibly different.
        double wrong = srgb_encode(lin[c] * a);
        EXPECT_GT(std::abs(dst.at(int(x), 0, c) - wrong), 1e-3) << x << "," << c;
      }
    }
    EXPECT_EQ(dst.at(int(x), 0, 3), src.at(int(x), 0, 3));  // alpha untouched, bit for bit
  }
  const int last = int(straight.size());
  for (int c = 0; c < 4; ++c) EXPECT_EQ(dst.at(last, 0, c), 0.0f);

  // Without naming the alpha channel, channel 3 is just copied and RGB is taken as straight.
  Image plain = convert(src, "ACEScg", "sRGB - Texture");
  for (int x = 0; x < last; ++x) {
    EXPECT_EQ(plain.at(x, 0, 3), src.at(x, 0, 3));
    Vector3d lin = m * rgb_at(src, x);
    EXPECT_NEAR(plain.at(x, 0, 0), srgb_encode(lin[0]), 2e-5);
  }
}

TEST(ConvertColour, ExtraChannelsAreCopied) {
  Image src = row_of({{0.2f, 0.3f, 0.4f, 0.5f, -7.0f, 1e20f}, {1, 0, 0, 1, 0.125f, -0.0f}});
  Image dst = convert(src, "ACEScg", "Linear Rec.709 (sRGB)", 3);
  for (int x = 0; x < 2; ++x)
    for (int c = 3; c < 6; ++c) {
      float s = src.at(x, 0, c), d = dst.at(x, 0, c);
      EXPECT_EQ(std::memcmp(&s, &d, sizeof s), 0) << x << "," << c;
    }
  EXPECT_NEAR(dst.at(0, 0, 0), (ap1_to_rec709() * rgb_at(src, 0))[0], 1e-5);
}

TEST(ConvertColour, GreyImagesMatchTheRgbResult) {
  const std::vector<float> greys = {0.0f, 0.001f, 0.02f, 0.18f, 0.5f, 0.9f, 1.0f, 3.0f};
  Image grey(Rect::from_size(int(greys.size()), 1), 1);
  Image grey_alpha(grey.bounds(), 2);
  Image rgb(grey.bounds(), 3);
  for (int x = 0; x < int(greys.size()); ++x) {
    grey.at(x, 0, 0) = greys[std::size_t(x)];
    grey_alpha.at(x, 0, 0) = greys[std::size_t(x)] * 0.5f;  // premultiplied by 0.5
    grey_alpha.at(x, 0, 1) = 0.5f;
    for (int c = 0; c < 3; ++c) rgb.at(x, 0, c) = greys[std::size_t(x)];
  }
  for (const auto& [from, to] :
       {std::pair{"sRGB - Texture", "Linear Rec.709 (sRGB)"}, std::pair{"ACEScg", "sRGB - Texture"},
        std::pair{"ACES2065-1", "ACEScg"}}) {
    Image g = convert(grey, from, to);
    Image ga = convert(grey_alpha, from, to, 1);
    Image c = convert(rgb, from, to);
    for (int x = 0; x < int(greys.size()); ++x) {
      // Neutral in, neutral out: the RGB result is grey, and the 1-channel result is that grey.
      EXPECT_NEAR(c.at(x, 0, 0), c.at(x, 0, 1), 2e-5) << from << " " << greys[std::size_t(x)];
      EXPECT_NEAR(c.at(x, 0, 2), c.at(x, 0, 1), 2e-5) << from << " " << greys[std::size_t(x)];
      EXPECT_NEAR(g.at(x, 0, 0), c.at(x, 0, 1), 1e-5) << from << " " << greys[std::size_t(x)];
      EXPECT_NEAR(ga.at(x, 0, 0), c.at(x, 0, 1) * 0.5f, 1e-5) << from;
      EXPECT_EQ(ga.at(x, 0, 1), 0.5f);
    }
  }
  // And against the curve itself.
  Image g = convert(grey, "sRGB", "lin_rec709");
  for (int x = 0; x < int(greys.size()); ++x)
    EXPECT_NEAR(g.at(x, 0, 0), srgb_decode(greys[std::size_t(x)]),
                1e-5 * std::max(1.0, double(greys[std::size_t(x)])));
}

TEST(ConvertColour, DisplayViewOfAcesWhiteIsDisplayWhite) {
  Image white = row_of({{1, 1, 1}, {0.18f, 0.18f, 0.18f}});
  Image shown = convert(white, "ACES2065-1", "sRGB", -1, "Un-tone-mapped");
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(shown.at(0, 0, c), 1.0f, 1e-4) << c;
    EXPECT_NEAR(shown.at(1, 0, c), srgb_encode(0.18), 1e-4) << c;
  }
  // Rec.709 display: BT.1886 2.4 gamma, so 0.18 shows as 0.18^(1/2.4).
  Image tv = convert(white, "ACES2065-1", "Rec.709", -1, "Un-tone-mapped");
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(tv.at(0, 0, c), 1.0f, 1e-4) << c;
    EXPECT_NEAR(tv.at(1, 0, c), std::pow(0.18, 1 / 2.4), 1e-4) << c;
  }
  // The tone-mapped view darkens scene white (the ACES RRT maps 1.0 well below display white).
  Image sdr = convert(white, "ACES2065-1", "sRGB", -1, "ACES 1.0 - SDR Video");
  EXPECT_LT(sdr.at(0, 0, 1), 0.95f);
  EXPECT_GT(sdr.at(0, 0, 1), sdr.at(1, 0, 1));
}

TEST(ConvertColour, UntonemappedViewIsMatrixThenCurve) {
  // From ACEScg and from ACES2065-1: the display's Rec.709 primaries, then the sRGB curve.
  Image src = row_of(in_gamut_acescg());
  Image shown = convert(src, "ACEScg", "sRGB", -1, "Un-tone-mapped");
  Matrix3d m = ap1_to_rec709();
  for (int x = 0; x < src.bounds().width(); ++x) {
    Vector3d lin = m * rgb_at(src, x);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(shown.at(x, 0, c), srgb_encode(lin[c]), 5e-5) << x;
  }
  Matrix3d xyz_to_709 = rgb_to_xyz(kRec709).inverse();
  Image aces = row_of({{0.3f, 0.6f, 0.1f}, {0.9f, 0.2f, 0.05f}});
  Image aces_shown = convert(aces, "ACES2065-1", "sRGB", -1, "Un-tone-mapped");
  for (int x = 0; x < 2; ++x) {
    Vector3d lin = xyz_to_709 * ap0_to_xyz_d65() * rgb_at(aces, x);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(aces_shown.at(x, 0, c), srgb_encode(std::max(lin[c], 0.0)), 5e-5) << x;
  }
}

TEST(ConvertColour, InPlaceAndRegion) {
  Image src = row_of(in_gamut_acescg());
  Image expected = convert(src, "ACEScg", "sRGB - Texture");
  Image in_place = src;
  convert_colour(config(), in_place, in_place, in_place.bounds(),
                 {"ACEScg", "sRGB - Texture", "", -1});
  EXPECT_EQ(std::memcmp(in_place.data(), expected.data(),
                        std::size_t(src.bounds().area()) * 3 * sizeof(float)),
            0);
  // Only the region changes.
  Image part(src.bounds(), 3, -1.0f);
  const Rect region{2, 0, 5, 1};
  convert_colour(config(), part, src, region, {"ACEScg", "sRGB - Texture", "", -1});
  for (int x = 0; x < src.bounds().width(); ++x)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(part.at(x, 0, c), region.contains(x, 0) ? expected.at(x, 0, c) : -1.0f) << x;
}

TEST(ConvertColour, Errors) {
  Image rgb(Rect::from_size(4, 4), 3), rgba(Rect::from_size(4, 4), 4),
      small(Rect::from_size(2, 2), 3);
  auto kind = [](const std::optional<Error>& e) {
    EXPECT_TRUE(e.has_value());
    return e ? e->kind() : ErrorKind::Transient;
  };
  EXPECT_EQ(kind(error_of([&] {
              convert_colour(config(), rgba, rgb, rgb.bounds(), {"ACEScg", "sRGB", "", -1});
            })),
            ErrorKind::Processing);
  EXPECT_EQ(kind(error_of([&] {
              convert_colour(config(), small, rgb, rgb.bounds(), {"ACEScg", "sRGB", "", -1});
            })),
            ErrorKind::Processing);
  EXPECT_EQ(kind(error_of([&] {
              convert_colour(config(), rgb, rgb, rgb.bounds(), {"ACEScg", "no such space", "", -1});
            })),
            ErrorKind::BadInput);
  // An alpha channel the image does not have.
  for (int alpha : {3, 7, -2})
    EXPECT_EQ(kind(error_of([&] {
                convert_colour(config(), rgb, rgb, rgb.bounds(), {"ACEScg", "sRGB", "", alpha});
              })),
              ErrorKind::Processing)
        << alpha;
  EXPECT_EQ(
      kind(error_of([&] {
        convert_colour(config(), rgb, rgb, rgb.bounds(), {"ACEScg", "sRGB", "No such view", -1});
      })),
      ErrorKind::BadInput);
  EXPECT_EQ(kind(error_of([&] {
              convert_colour(config(), rgb, rgb, rgb.bounds(),
                             {"ACEScg", "No display", "Un-tone-mapped", -1});
            })),
            ErrorKind::BadInput);
}

TEST(ConvertColour, DeterministicAcrossThreadsAndTiles) {
  const Rect bounds{-5, 3, 1020, 771};
  Image src(bounds, 4);
  std::uint32_t state = 99u;
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) {
      for (int c = 0; c < 4; ++c) {
        state = state * 1664525u + 1013904223u;
        src.at(x, y, c) = float(state >> 8) / float(1u << 24) * (c == 3 ? 1.0f : 2.0f);
      }
      for (int c = 0; c < 3; ++c) src.at(x, y, c) *= src.at(x, y, 3);
    }
  auto run = [&](int threads, int tile) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Image dst(bounds, 4);
    ColourTransformOptions options{"ACEScg", "sRGB", "ACES 1.0 - SDR Video", 3};
    if (tile == 0) {
      convert_colour(config(), dst, src, bounds, options);
    } else {
      for (int y = bounds.y0; y < bounds.y1; y += tile)
        for (int x = bounds.x0; x < bounds.x1; x += tile)
          convert_colour(config(), dst, src, intersect(bounds, Rect{x, y, x + tile, y + tile}),
                         options);
    }
    return dst;
  };
  const std::size_t bytes = std::size_t(bounds.area()) * 4 * sizeof(float);
  Image one = run(1, 0), two = run(2, 0), tiles = run(2, 61);
  EXPECT_EQ(std::memcmp(one.data(), two.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(one.data(), tiles.data(), bytes), 0);
}

// ---------------------------------------------------------------------------------------------
// The steps of a transform, for programs outside OCIO

using Kind = ColourStep::Kind;

std::vector<Kind> kinds(const std::vector<ColourStep>& steps) {
  std::vector<Kind> k;
  for (const ColourStep& s : steps) k.push_back(s.kind);
  return k;
}

Matrix3d linear_part(const ColourStep& s) {
  Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = s.matrix[std::size_t(r * 4 + c)];
  return m;
}

TEST(ColourProgram, DataViewIsACopy) {
  const auto steps = colour_program(config(), {"ACEScg", "sRGB", "Raw", -1}, 1e6);
  ASSERT_TRUE(steps.has_value());
  EXPECT_TRUE(steps->empty());
}

TEST(ColourProgram, UntoneMappedIsTheBradfordMatrixThenTheSrgbCurve) {
  const auto steps = colour_program(config(), {"ACEScg", "sRGB", "Un-tone-mapped", -1}, 1e6);
  ASSERT_TRUE(steps.has_value());
  ASSERT_EQ(kinds(*steps), (std::vector<Kind>{Kind::matrix, Kind::mon_curve_to_encoded}));
  EXPECT_LT((linear_part((*steps)[0]) - ap1_to_rec709()).cwiseAbs().maxCoeff(), 1e-6);
  for (int r = 0; r < 3; ++r) EXPECT_EQ((*steps)[0].matrix[std::size_t(r * 4 + 3)], 0.0);
  // IEC 61966-2-1's exponent 2.4 and offset 0.055.
  for (int c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ((*steps)[1].gamma[std::size_t(c)], 2.4);
    EXPECT_DOUBLE_EQ((*steps)[1].curve_offset[std::size_t(c)], 0.055);
  }
}

TEST(ColourProgram, ConversionsBothWaysAreInverseMatrices) {
  const auto there = colour_program(config(), {"ACEScg", "Linear Rec.709 (sRGB)", "", -1}, 1e6);
  const auto back = colour_program(config(), {"Linear Rec.709 (sRGB)", "ACEScg", "", -1}, 1e6);
  ASSERT_TRUE(there.has_value() && back.has_value());
  ASSERT_EQ(kinds(*there), std::vector<Kind>{Kind::matrix});
  ASSERT_EQ(kinds(*back), std::vector<Kind>{Kind::matrix});
  EXPECT_LT((linear_part(there->front()) - ap1_to_rec709()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((linear_part(back->front()) * linear_part(there->front()) - Matrix3d::Identity())
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
}

TEST(ColourProgram, AcesViewIsTheRrtAndOdtModulesInOrder) {
  const double limit = 65504.0 * 64.0;
  const auto steps =
      colour_program(config(), {"ACEScg", "sRGB", "ACES 1.0 - SDR Video", -1}, limit);
  ASSERT_TRUE(steps.has_value());
  // ACEScg to AP0; the RRT's glow and red modifier; AP0 clamped, to AP1, clamped, desaturated;
  // the tone curves in log10; the ODT's black/white scale, dim surround and AP1 to the display.
  EXPECT_EQ(kinds(*steps),
            (std::vector<Kind>{Kind::matrix, Kind::aces_glow_10, Kind::aces_red_mod_10, Kind::clamp,
                               Kind::matrix, Kind::clamp, Kind::matrix, Kind::log, Kind::table,
                               Kind::exp, Kind::matrix, Kind::aces_dark_to_dim_10, Kind::matrix,
                               Kind::mon_curve_to_encoded}));
  const auto table = std::find_if(steps->begin(), steps->end(),
                                  [](const ColourStep& s) { return s.kind == Kind::table; });
  ASSERT_NE(table, steps->end());
  // Its input is log10 of values clamped at 0 (so of the smallest normal float) up to at least
  // the limit's order.
  EXPECT_NEAR(table->x0, std::log10(std::numeric_limits<float>::min()), 1e-3);
  EXPECT_GT(table->x1, std::log10(limit) - 1);
  ASSERT_EQ(table->table.size(), std::size_t(3 * table->count));
  // Tone curves do not decrease.
  for (int c = 0; c < 3; ++c)
    for (int i = 1; i < table->count; ++i)
      ASSERT_GE(table->table[std::size_t(c * table->count + i)],
                table->table[std::size_t(c * table->count + i - 1)])
          << c << " " << i;
}

TEST(ColourProgram, A3dLutViewHasNoSteps) {
  test::TempDir dir;
  {
    std::FILE* f = std::fopen((dir / "swap.cube").c_str(), "w");
    ASSERT_NE(f, nullptr);
    // Red and blue exchanged: a lattice no closed-form step describes.
    std::fputs("LUT_3D_SIZE 2\n", f);
    for (int b = 0; b < 2; ++b)
      for (int g = 0; g < 2; ++g)
        for (int r = 0; r < 2; ++r) std::fprintf(f, "%d %d %d\n", b, g, r);
    std::fclose(f);
    f = std::fopen((dir / "config.ocio").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "ocio_profile_version: 2.1\n"
        "search_path: \".\"\n"
        "roles: {default: lin, scene_linear: lin, data: raw, reference: lin}\n"
        "file_rules:\n  - !<Rule> {name: Default, colorspace: default}\n"
        "displays:\n  d:\n    - !<View> {name: lut, colorspace: looked}\n"
        "colorspaces:\n"
        "  - !<ColorSpace> {name: lin}\n"
        "  - !<ColorSpace> {name: raw, isdata: true}\n"
        "  - !<ColorSpace> {name: looked, from_scene_reference: !<FileTransform> "
        "{src: swap.cube, interpolation: tetrahedral}}\n",
        f);
    std::fclose(f);
  }
  const auto lut_config = ColourConfig::from_file(dir / "config.ocio");
  EXPECT_FALSE(colour_program(*lut_config, {"lin", "d", "lut", -1}, 1e6).has_value());
}

}  // namespace
}  // namespace crease
