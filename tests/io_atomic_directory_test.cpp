// SPDX-License-Identifier: Apache-2.0
// AtomicDirectory: a folder of outputs appears whole or not at all, and replaces only an earlier
// output of the same kind.
#include <fstream>
#include <iterator>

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
  {
    AtomicDirectory first(dir / "earlier", "stamp.json");
    touch(first.temporary() / "stamp.json");
    fs::create_directories(first.temporary() / "sub");
    touch(first.temporary() / "sub" / "old.txt");
    first.commit();
  }
  {
    std::ifstream manifest(dir / "earlier" / AtomicDirectory::kManifestName);
    const std::string listed((std::istreambuf_iterator<char>(manifest)),
                             std::istreambuf_iterator<char>());
    EXPECT_EQ(listed, "stamp.json\nsub\nsub/old.txt\n");
  }
  fs::create_directories(dir / "empty");
  for (const char* name : {"earlier", "empty"}) {
    AtomicDirectory out(dir / name, "stamp.json");
    touch(out.temporary() / "stamp.json");
    touch(out.temporary() / "new.txt");
    out.commit();
    EXPECT_TRUE(fs::exists(dir / name / "new.txt")) << name;
    EXPECT_FALSE(fs::exists(dir / name / "sub")) << name;
  }
  EXPECT_EQ(hidden_entries(dir.path()), 0);
}

TEST(AtomicDirectory, NeverDeletesWhatTheCommandDidNotWrite) {
  // A folder that merely holds a file named like the stamp was taken for an earlier output and
  // replaced, with every other file in it. Now only what the manifest lists is replaced.
  test::TempDir dir;
  fs::create_directories(dir / "shoot");
  touch(dir / "shoot" / "stamp.json");
  touch(dir / "shoot" / "take1.exr", "a day's work");
  test::expect_bad_input([&] { AtomicDirectory(dir / "shoot", "stamp.json"); },
                         {"shoot", "is not an earlier output", ".crease-written"});
  EXPECT_EQ(read(dir / "shoot" / "take1.exr"), "a day's work");

  // An earlier output to which someone added a file since: refused, naming the file.
  {
    AtomicDirectory first(dir / "out", "stamp.json");
    touch(first.temporary() / "stamp.json");
    first.commit();
  }
  fs::create_directories(dir / "out" / "notes");
  touch(dir / "out" / "notes" / "todo.txt", "keep");
  test::expect_bad_input([&] { AtomicDirectory(dir / "out", "stamp.json"); },
                         {"out", "notes", "did not write"});
  EXPECT_EQ(read(dir / "out" / "notes" / "todo.txt"), "keep");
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
                         {"photos", "is not an earlier output", "stamp.json"});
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
