// SPDX-License-Identifier: Apache-2.0
// AtomicDirectory: a folder of outputs appears whole or not at all, and replaces only an earlier
// output of the same kind.
#include <fstream>

#include <gtest/gtest.h>

#include "io/atomic_directory.h"
#include "tests/expect_error.h"
#include "tests/test_support.h"

namespace crease {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p, const std::string& text = "x") {
  std::ofstream(p) << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  return s;
}

int hidden_entries(const fs::path& folder) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(folder))
    n += e.path().filename().string().rfind(".", 0) == 0;
  return n;
}

TEST(AtomicDirectory, AppearsOnlyOnCommit) {
  test::TempDir dir;
  {
    AtomicDirectory out(dir / "result", "stamp.json");
    EXPECT_TRUE(fs::is_directory(out.temporary()));
    EXPECT_EQ(out.temporary().parent_path(), fs::absolute(dir.path()));
    touch(out.temporary() / "a.txt");
    EXPECT_FALSE(fs::exists(dir / "result"));
  }
  // Destroyed without commit: nothing is left, not even the temporary.
  EXPECT_FALSE(fs::exists(dir / "result"));
  EXPECT_EQ(hidden_entries(dir.path()), 0);

  AtomicDirectory out(dir / "result/", "stamp.json");
  touch(out.temporary() / "a.txt", "first");
  touch(out.temporary() / "stamp.json");
  out.commit();
  EXPECT_EQ(read(dir / "result" / "a.txt"), "first");
  EXPECT_EQ(hidden_entries(dir.path()), 0);
}

TEST(AtomicDirectory, ReplacesAnEarlierOutputOrAnEmptyFolder) {
  test::TempDir dir;
  fs::create_directories(dir / "earlier");
  touch(dir / "earlier" / "stamp.json");
  touch(dir / "earlier" / "old.txt");
  fs::create_directories(dir / "empty");
  for (const char* name : {"earlier", "empty"}) {
    AtomicDirectory out(dir / name, "stamp.json");
    touch(out.temporary() / "stamp.json");
    touch(out.temporary() / "new.txt");
    out.commit();
    EXPECT_TRUE(fs::exists(dir / name / "new.txt")) << name;
    EXPECT_FALSE(fs::exists(dir / name / "old.txt")) << name;
  }
  EXPECT_EQ(hidden_entries(dir.path()), 0);
}

TEST(AtomicDirectory, RefusesFilesOtherFoldersAndMissingParents) {
  test::TempDir dir;
  touch(dir / "file.txt");
  test::expect_bad_input([&] { AtomicDirectory(dir / "file.txt", "stamp.json"); },
                         {"file.txt", "is not a folder"});
  fs::create_directories(dir / "photos");
  touch(dir / "photos" / "mine.jpg");
  test::expect_bad_input([&] { AtomicDirectory(dir / "photos", "stamp.json"); },
                         {"photos", "holds other files", "stamp.json"});
  EXPECT_TRUE(fs::exists(dir / "photos" / "mine.jpg"));
  test::expect_bad_input([&] { AtomicDirectory(dir / "missing" / "out", "stamp.json"); },
                         {"does not exist"});
  // An earlier output that holds the working folder cannot be renamed away under it.
  fs::create_directories(dir / "earlier" / "inside");
  touch(dir / "earlier" / "stamp.json");
  const fs::path previous = fs::current_path();
  fs::current_path(dir / "earlier" / "inside");
  test::expect_bad_input([&] { AtomicDirectory(dir / "earlier", "stamp.json"); },
                         {"working folder is inside it"});
  test::expect_bad_input([&] { AtomicDirectory(".", "stamp.json"); },
                         {"working folder is inside it"});
  fs::current_path(previous);
  EXPECT_EQ(hidden_entries(dir.path()), 0);
}

TEST(AtomicDirectory, CommitWithoutTheStampIsAnError) {
  test::TempDir dir;
  AtomicDirectory out(dir / "result", "stamp.json");
  try {
    out.commit();
    ADD_FAILURE() << "committed without its stamp";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Processing);
  }
  EXPECT_FALSE(fs::exists(dir / "result"));
}

}  // namespace
}  // namespace crease
