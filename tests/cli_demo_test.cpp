// SPDX-License-Identifier: Apache-2.0
// `crease demo --quick` end to end: the method on the sample capture must recover what the
// capture's truth says, within bounds set by what the truth allows (below), and its output folder
// appears whole or not at all.
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/image_file.h"
#include "tests/cli_run.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// One quick demo for every test here (it takes a minute on two cores).
class Demo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The demo's folder sits alone in a folder of this test's, so that the check for left-over
    // temporaries beside it sees only the demo's (other tests write theirs in /tmp meanwhile).
    parent_ = new fs::path(fs::temp_directory_path() /
                           ("crease-cli-demo-test-" + std::to_string(::getpid())));
    fs::remove_all(*parent_);
    fs::create_directories(*parent_);
    folder_ = new fs::path(*parent_ / "demo");
    run_ = new test::RunResult(test::run_crease({"demo", "--quick", "--out", folder_->string()}));
    if (run_->code == 0) summary_ = new json(json::parse(std::ifstream(*folder_ / "summary.json")));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*parent_);
    delete parent_;
    delete folder_;
    delete run_;
    delete summary_;
  }
  void SetUp() override {
    ASSERT_EQ(run_->code, 0) << *run_;
    ASSERT_NE(summary_, nullptr);
  }
  static const json& summary() { return *summary_; }
  static const fs::path& folder() { return *folder_; }
  static const std::string& run_output() { return run_->out; }

 private:
  static inline fs::path* parent_ = nullptr;
  static inline fs::path* folder_ = nullptr;
  static inline test::RunResult* run_ = nullptr;
  static inline json* summary_ = nullptr;
};

TEST_F(Demo, WritesTheContactSheetAndSaysWhere) {
  for (const char* file : {"contact_sheet.exr", "contact_sheet.png", "summary.json", "commands.txt",
                           "log.txt", "expression_space/EXAMPLES.json", "held_out/weights.json",
                           "held_out/detail_uv.exr", "capture/CAPTURE.json"})
    EXPECT_TRUE(fs::is_regular_file(folder() / file)) << file;
  // Three lights by three versions of 256² renders, 4 px apart and around, after the label
  // strips at scale 2: the column header one 18-pixel line of text and the gap; the row header
  // "grazing_top" (11 glyphs, 2 × 65 pixels) and the gap.
  const ImageFile sheet = read_image(folder() / "contact_sheet.exr");
  EXPECT_EQ(sheet.pixels.bounds(), Rect::from_size(134 + 4 + 3 * 260, 22 + 4 + 3 * 260));
  EXPECT_EQ(read_image(folder() / "contact_sheet.png").pixels.bounds(), sheet.pixels.bounds());
  EXPECT_NE(run_output().find(folder().string()), std::string::npos);
  EXPECT_NE(run_output().find("synthesized detail"), std::string::npos);
  EXPECT_FALSE(test::has_temporary(folder().parent_path()));
}

// The lookdev of the relit face: every (light, variant) and the 12-step key orbit, measured
// against the truth; each render as `crease render` of its relit view (the same SCENE.json, as
// the demo wrote it for the relit images) would make it.
TEST_F(Demo, WritesTheLookdevOfTheRelitFace) {
  const fs::path lookdev = folder() / "lookdev";
  EXPECT_TRUE(fs::is_regular_file(lookdev / "index.html"));
  std::ifstream in(lookdev / "metrics.json");
  const json metrics = json::parse(in);
  EXPECT_EQ(metrics["reference"], "truth");
  ASSERT_EQ(metrics["renders"].size(), (3u + 12u) * 3u);
  for (const json& r : metrics["renders"]) {
    EXPECT_EQ(r["status"], "ok") << r;
    if (r["variant"] == "truth") continue;
    EXPECT_GT(r["relative_rmse"].get<double>(), 0) << r;
    EXPECT_TRUE(fs::is_regular_file(lookdev / r["differences"]["flip"].get<std::string>()));
  }
  // The lookdev's key_left renders are the surface-only relit images' beauty: the same scene,
  // lights and samples.
  for (const char* variant : {"no_detail", "synthesized", "truth"}) {
    const ImageFile relit = read_image(
        folder() / "relight" / fmt::format("key_left_{}_surface.exr", variant), {"R,G,B,A", ""});
    const ImageFile look =
        read_image(lookdev / "renders" / "camera" / "key_left" / fmt::format("{}.exr", variant));
    EXPECT_EQ(look.header.channel_names, (std::vector<std::string>{"R", "G", "B", "A"}));
    ASSERT_EQ(relit.pixels.size(), look.pixels.size());
    EXPECT_EQ(
        std::memcmp(relit.pixels.data(), look.pixels.data(), relit.pixels.size() * sizeof(float)),
        0)
        << variant;
  }
}

// Markers are ~0.43 mm per pixel in the side photos; a marker triangulated half a pixel's width
// off (0.2 mm RMS, ~1 mm at worst where a dot curls round the nose tip) would be misdetected.
TEST_F(Demo, TriangulatesEveryMarkerToWithinHalfAPixel) {
  const json& t = summary()["triangulation"];
  EXPECT_EQ(t["left_out"], 0);
  EXPECT_EQ(t["markers"], 6 * 44);
  EXPECT_LT(t["rms_mm"].get<double>(), 0.2);
  EXPECT_LT(t["max_mm"].get<double>(), 1.0);
  // The thin-plate fit through 44 markers follows the face to well under the wrinkles' ~7 mm.
  // Its error is measured wherever the front photos see the face, which reaches past the
  // markers: the jaw's sides beyond the cheek markers and the neck 40 mm below the chin, where
  // the spline extrapolates (2–4 mm there, under 1 mm among the markers).
  EXPECT_LT(summary()["fit"]["rms_mm"].get<double>(), 1.5);
}

TEST_F(Demo, RecoversNormalsAndDetail) {
  // Photometric stereo on noiseless-but-for-the-camera Lambertian photos: within a degree.
  EXPECT_LT(summary()["sfs"]["mean_deg"].get<double>(), 1.0);
  // Each example's baked detail must be closer to the truth than no detail at all, by about half:
  // the frown's lines (~170 texels between the brows) and the squint's (round the eyes) sit
  // beside the lid creases and the glabella's markers, where the fit registers the detail least
  // well (the spline between the glabella and inner-brow markers bows the frown's lines), at
  // 0.51-0.52 of no detail.
  for (const auto& [name, e] : summary()["examples"].items())
    EXPECT_LT(e["error_deg"].get<double>(), 0.55 * e["no_detail_deg"].get<double>()) << name;
}

TEST_F(Demo, SolvesTheHeldOutWeightsAndSynthesizesItsDetail) {
  // Markers move linearly with the latent weights: the solve finds them to within 0.05 (a
  // twentieth of an expression).
  EXPECT_LT(summary()["weights"]["max_error"].get<double>(), 0.05);
  const json& h = summary()["held_out"];
  EXPECT_LT(h["error_deg"].get<double>(), 0.5 * h["no_detail_deg"].get<double>());
}

TEST_F(Demo, RelitSynthesizedDetailIsCloserToTheTruthThanNoDetail) {
  ASSERT_EQ(summary()["relight"].size(), 3u);
  for (const json& r : summary()["relight"]) {
    const std::string light = r["light"];
    EXPECT_LT(r["rmse_synthesized"].get<double>(), r["rmse_no_detail"].get<double>()) << light;
    // The detail's effect on the relit image (the true face with and without its detail) is
    // reproduced by the synthesized detail to within 60% of its size: the synthesized detail map
    // itself is within ~40% of the truth's deflection (held_out above), and shading adds the
    // renders' noise.
    EXPECT_LT(r["detail_effect_error"].get<double>(), 0.6 * r["detail_effect_rms"].get<double>())
        << light;
  }
}

TEST(DemoOutput, ABadOutputFolderIsBadInputBeforeAnyWork) {
  test::TempDir dir;
  const fs::path file = test::write_text(dir / "taken.txt", "mine\n");
  test::RunResult r = test::run_crease({"demo", "--quick", "--out", file.string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("taken.txt"), std::string::npos) << r;
  EXPECT_NE(r.err.find("not a folder"), std::string::npos) << r;
  test::write_text(dir / "photos" / "mine.jpg", "x");
  r = test::run_crease({"demo", "--quick", "--out", (dir / "photos").string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("is not an earlier output"), std::string::npos) << r;
  r = test::run_crease({"sample-capture", "--out", (dir / "missing" / "capture").string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r;
  EXPECT_FALSE(test::has_temporary(dir.path())) << r;
  EXPECT_EQ(std::ifstream(file).get(), 'm');
}

}  // namespace
}  // namespace crease
