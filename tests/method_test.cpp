// SPDX-License-Identifier: Apache-2.0
// The set-up both front ends share (method/): the intensity-range and light choices against the
// node calls they stand for and against a rendered sphere's known Imin and Imax, and the working
// photo's clipping.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "evaluation/lambertian.h"
#include "method/intensity_range_choice.h"
#include "method/light_choice.h"
#include "method/working_photo.h"
#include "nodes/image/image.h"
#include "tests/expect_error.h"

namespace crease {
namespace {

constexpr float kAmbient = 0.1f, kAlbedo = 0.8f;

// A sphere of radius 40 px centred in a 101² image (N = (u, v, √(1 − u² − v²)), v up), its
// silhouette, and its Lambertian photo I = ambient + albedo · max(0, N·S).
struct SpherePhoto {
  Image normals{Rect::from_size(101, 101), 4}, mask{Rect::from_size(101, 101), 1};
  Image photo{Rect::from_size(101, 101), 1};
  explicit SpherePhoto(const Eigen::Vector3f& light) {
    for (int y = 0; y < 101; ++y)
      for (int x = 0; x < 101; ++x) {
        const double u = (x - 50) / 40.0, v = (50 - y) / 40.0, rr = u * u + v * v;
        if (rr >= 1) continue;
        float* n = normals.pixel(x, y);
        n[0] = float(u), n[1] = float(v), n[2] = float(std::sqrt(1 - rr)), n[3] = 1;
        mask.at(x, y, 0) = 1;
      }
    render_lambertian(photo, normals, photo.bounds(), {light, kAlbedo, kAmbient});
  }
};

IntensityRangeChoice::Names names() {
  return {"face.exr",     "target.exr",         "--range 0.2,0.7",
          "drop --range", "--calibration-mask", "the mask m.png"};
}

const Eigen::Vector3f kLight = Eigen::Vector3f(0.3f, 0.2f, 1).normalized();

TEST(IntensityRangeChoice, AutoIsThePercentilesInsideTheMask) {
  const SpherePhoto s(kLight);
  IntensityRangeChoice choice;
  choice.names = names();
  const ChosenIntensityRange chosen =
      choose_intensity_range(choice, s.photo, s.mask, ConstImageView(), kLight);
  const IntensityRange direct = intensity_range(s.photo, s.mask, s.photo.bounds());
  EXPECT_EQ(chosen.range.imin, direct.imin);
  EXPECT_EQ(chosen.range.imax, direct.imax);
  EXPECT_EQ(chosen.source, "face.exr percentiles 1/99");
  EXPECT_TRUE(reads_whole_photo(choice));
}

TEST(IntensityRangeChoice, GivenNumbersPassThrough) {
  const SpherePhoto s(kLight);
  IntensityRangeChoice choice;
  choice.names = names();
  choice.given = {0.2f, 0.7f};
  const ChosenIntensityRange chosen =
      choose_intensity_range(choice, s.photo, s.mask, ConstImageView(), kLight);
  EXPECT_EQ(chosen.range.imin, 0.2f);
  EXPECT_EQ(chosen.range.imax, 0.7f);
  EXPECT_EQ(chosen.source, "--range 0.2,0.7");
  EXPECT_FALSE(reads_whole_photo(choice));
}

TEST(IntensityRangeChoice, SphereGivesTheRenderedAmbientAndAlbedo) {
  const SpherePhoto subject(kLight), target(kLight);
  IntensityRangeChoice choice;
  choice.names = names();
  choice.target = CalibrationTarget::Sphere;
  choice.target_luminance = target.photo;
  choice.target_mask = target.mask;
  const ChosenIntensityRange chosen =
      choose_intensity_range(choice, subject.photo, subject.mask, ConstImageView(), kLight);
  const IntensityRange direct =
      calibrate_sphere(target.photo, target.mask, target.photo.bounds(), kLight);
  EXPECT_EQ(chosen.range.imin, direct.imin);
  EXPECT_EQ(chosen.range.imax, direct.imax);
  // Against the truth the photo was rendered with: I = 0.1 + 0.8 (N·S).
  EXPECT_NEAR(chosen.range.imin, kAmbient, 0.01);
  EXPECT_NEAR(chosen.range.imax, kAmbient + kAlbedo, 0.01);
  EXPECT_EQ(chosen.source, "calibration sphere target.exr");
  EXPECT_FALSE(reads_whole_photo(choice));
}

TEST(IntensityRangeChoice, CardGivesImaxAndThePercentilesImin) {
  const SpherePhoto subject(kLight);
  Image card(Rect::from_size(8, 8), 1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) card.at(x, y, 0) = 0.85f;
  IntensityRangeChoice choice;
  choice.names = names();
  choice.target = CalibrationTarget::Card;
  choice.target_luminance = card;
  const ChosenIntensityRange chosen =
      choose_intensity_range(choice, subject.photo, subject.mask, ConstImageView(), kLight);
  EXPECT_EQ(chosen.range.imax, 0.85f);
  EXPECT_EQ(chosen.range.imin,
            intensity_range(subject.photo, subject.mask, subject.photo.bounds()).imin);
  EXPECT_EQ(chosen.source, "face.exr percentiles 1/99, Imax from calibration card target.exr");
}

TEST(IntensityRangeChoice, UnusableChoicesAreBadInputNamingTheirSource) {
  const SpherePhoto s(kLight);
  std::string message;
  IntensityRangeChoice sphere;
  sphere.names = names();
  sphere.target = CalibrationTarget::Sphere;
  sphere.target_luminance = s.photo;
  sphere.given = {0.1f, 0.9f};
  sphere.target_mask = s.mask;
  const auto choose = [&](const IntensityRangeChoice& c, const ConstImageView& photo) {
    return [&c, photo, &s] { choose_intensity_range(c, photo, s.mask, ConstImageView(), kLight); };
  };
  EXPECT_EQ(test::error_kind_of(choose(sphere, s.photo), &message), ErrorKind::BadInput);
  EXPECT_EQ(message, "target.exr: a calibration sphere gives both Imin and Imax; drop --range");
  sphere.given.reset();
  sphere.target_mask = ConstImageView();
  EXPECT_EQ(test::error_kind_of(choose(sphere, s.photo), &message), ErrorKind::BadInput);
  EXPECT_EQ(message, "target.exr: a calibration sphere needs --calibration-mask (its silhouette)");

  // A subject with no shading: every percentile is the same value.
  Image flat(s.photo.bounds(), 1);
  IntensityRangeChoice automatic;
  automatic.names = names();
  EXPECT_EQ(test::error_kind_of(choose(automatic, flat), &message), ErrorKind::BadInput);
  EXPECT_EQ(message,
            "face.exr percentiles 1/99: Imax (0) must exceed Imin (0) inside the mask m.png: the "
            "subject shows no shading there");
  IntensityRangeChoice reversed;
  reversed.names = names();
  reversed.given = {0.7f, 0.2f};
  EXPECT_EQ(test::error_kind_of(choose(reversed, s.photo), &message), ErrorKind::BadInput);
  EXPECT_EQ(message, "--range 0.2,0.7: Imax (0.2) must exceed Imin (0.7)");
}

TEST(LightChoice, GivenLightIsNormalisedAndMustFaceTheCamera) {
  const Eigen::Vector3f s = given_light({0, 3, 4}, "--light 0,3,4");
  EXPECT_FLOAT_EQ(s.y(), 0.6f);
  EXPECT_FLOAT_EQ(s.z(), 0.8f);
  std::string message;
  EXPECT_EQ(test::error_kind_of(
                [] {
                  given_light({1, 0, 0}, "--light 1,0,0");
                },
                &message),
            ErrorKind::BadInput);
  EXPECT_EQ(message.rfind("--light 1,0,0: the light is behind the subject", 0), 0u) << message;
  EXPECT_EQ(test::error_kind_of([] {
              given_light({0, 0, 0}, "--light 0,0,0");
            }),
            ErrorKind::BadInput);
}

TEST(LightChoice, EstimatedLightOfARenderedSphere) {
  const SpherePhoto s(kLight);
  const Eigen::Vector3f estimate = estimated_light(s.photo, s.mask, ConstImageView(), "sphere");
  const double degrees =
      std::acos(std::clamp(double(estimate.dot(kLight)), -1.0, 1.0)) * 180 / 3.14159265358979323846;
  EXPECT_LT(degrees, 2.0);
  std::string message;
  const Image nothing(s.mask.bounds(), 1);
  EXPECT_EQ(test::error_kind_of([&] { estimated_light(s.photo, nothing, {}, "photo with mask"); },
                                &message),
            ErrorKind::BadInput);
  EXPECT_EQ(message.rfind("photo with mask: ", 0), 0u) << message;
}

TEST(WorkingPhoto, MarkClippedMakesEveryColourChannelOfALostPixelNaN) {
  Image photo(Rect::from_size(4, 1), 4);
  const float values[4][4] = {
      {0.2f, 0.3f, 0.4f, 1}, {0.2f, 0.95f, 0.4f, 1}, {0.1f, 0.1f, 0.1f, 1}, {1.5f, 0, 0, 0.5f}};
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 4; ++c) photo.at(x, 0, c) = values[x][c];
  Image top_code(photo.bounds(), 1);
  top_code.at(2, 0, 0) = 1;
  mark_clipped(photo, top_code, 0.9f);
  for (int x = 0; x < 4; ++x) {
    const bool lost = x != 0;
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(std::isnan(photo.at(x, 0, c)), lost) << "pixel " << x << " channel " << c;
    EXPECT_EQ(photo.at(x, 0, 3), values[x][3]) << "alpha is not colour";
  }
  EXPECT_EQ(photo.at(0, 0, 1), 0.3f);
  // Nothing to clip: nothing changes.
  Image untouched(Rect::from_size(1, 1), 3);
  untouched.at(0, 0, 0) = 5;
  mark_clipped(untouched, ConstImageView(), std::nullopt);
  EXPECT_EQ(untouched.at(0, 0, 0), 5);
}

}  // namespace
}  // namespace crease
