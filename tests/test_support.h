// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace crease::test {

/// ../shared/data beside the clone (or $CREASE_SHARED_DATA); empty when a user's clone has none.
inline std::filesystem::path shared_data() {
  if (const char* env = std::getenv("CREASE_SHARED_DATA"); env && *env) return env;
  std::filesystem::path p = std::filesystem::path(CREASE_SOURCE_DIR) / "../shared/data";
  std::error_code ec;
  return std::filesystem::is_directory(p, ec) ? std::filesystem::weakly_canonical(p)
                                              : std::filesystem::path();
}

/// Skips the calling test, saying why, when ../shared/data is absent.
#define CREASE_REQUIRE_SHARED_DATA()                                                      \
  do {                                                                                    \
    if (::crease::test::shared_data().empty())                                            \
      GTEST_SKIP() << "needs ../shared/data (evaluation data beside the clone); absent, " \
                      "so skipped";                                                       \
  } while (0)

/// A fresh empty folder for one test, removed when the test ends.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("crease-test-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace crease::test
