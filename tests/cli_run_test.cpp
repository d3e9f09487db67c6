// SPDX-License-Identifier: Apache-2.0
// `crease run` and `crease farm` as users and farms see them: a graph's steps give what the
// subcommands give, finished steps are skipped and --force remakes them, bad graphs are exit 2
// before any work, a failing frame leaves the others done, SIGTERM stops the run and leaves no
// temporaries, and each engine's job files, run as the engine would run them, make every frame
// bitwise equal to a local run.
#include "tests/cli_run.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/runtime/termination.h"
#include "io/atomic_output.h"
#include "io/frame_set.h"
#include "io/image_file.h"
#include "pipeline/frame_chunks.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::run_crease;
using test::RunResult;
using test::TempDir;
using test::write_text;

constexpr Rect kWindow{0, 0, 24, 16};

/// Smooth unit-ish normals that differ per `seed`.
Image normals(double seed) {
  Image n(kWindow, 4);
  for (int y = kWindow.y0; y < kWindow.y1; ++y)
    for (int x = kWindow.x0; x < kWindow.x1; ++x) {
      const double a = 0.6 * std::sin(0.3 * x + seed) * std::cos(0.2 * y - seed);
      float* p = n.pixel(x, y);
      p[0] = float(std::sin(a));
      p[1] = float(0.3 * std::cos(0.1 * x * seed));
      p[2] = float(std::cos(a));
      p[3] = 1.0f;
    }
  return n;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ino_t inode(const fs::path& path) {
  struct stat s {};
  return ::stat(path.c_str(), &s) == 0 ? s.st_ino : 0;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string frame_path(const std::string& pattern, int frame) {
  return fmt::format(fmt::runtime(pattern), frame);
}

/// Every file below `folder`, for "nothing was written" checks.
std::set<std::string> tree(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    names.insert(fs::relative(entry.path(), folder).string());
  return names;
}

const char* kGraph = R"({"steps": [
  {"name": "applied", "op": "apply",
   "inputs": {"base": "plates/neutral.exr", "diff": "work/detail.####.exr"},
   "outputs": {"output": "out/normals.####.exr"}, "params": {"mode": "rnm", "strength": 0.5}},
  {"name": "detail", "op": "diff",
   "inputs": {"expression": "plates/face.####.exr", "neutral": "plates/neutral.exr"},
   "outputs": {"-o": "work/detail.####.exr"}, "params": {"highpass": 4}}
]})";

/// A shot: a neutral and frames 1-5 of an expression, and the two-step graph above.
class CliRun : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_rgba_exr(dir / "plates/neutral.exr", normals(0.2), kWindow);
    for (int f = 1; f <= 5; ++f)
      test::write_rgba_exr(dir / frame_path("plates/face.{:04}.exr", f), normals(f), kWindow);
    fs::create_directories(dir / "work");
    fs::create_directories(dir / "out");
    graph = write_text(dir / "graph.json", kGraph);
  }
  RunResult run(std::vector<std::string> args) {
    args.insert(args.begin(), {"run", graph.string()});
    return run_crease(args);
  }
  fs::path out(int frame) const { return dir / frame_path("out/normals.{:04}.exr", frame); }
  fs::path detail(int frame) const { return dir / frame_path("work/detail.{:04}.exr", frame); }

  TempDir dir;
  fs::path graph;
};

TEST_F(CliRun, StepsRunInDependencyOrderAsTheirSubcommands) {
  const RunResult r = run({"--frames", "1-3"});
  ASSERT_EQ(r.code, 0) << r;
  // One line per frame and step with its time, each detail before its apply, and progress.
  const std::regex line(R"(run (\d)/6 \d+% frame (\d) (\w+) \((\w+)\) done \d+\.\d{3}s)");
  std::vector<std::string> order;
  for (std::sregex_iterator it(r.err.begin(), r.err.end(), line), end; it != end; ++it)
    order.push_back((*it)[2].str() + (*it)[3].str());
  EXPECT_EQ(order, (std::vector<std::string>{"1detail", "1applied", "2detail", "2applied",
                                             "3detail", "3applied"}))
      << r;
  EXPECT_EQ(count(r.err, "PROGRESS "), 6u) << r;
  EXPECT_NE(r.err.find("PROGRESS 50%"), std::string::npos) << r;
  EXPECT_NE(r.err.find("PROGRESS 100%"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(out(4)));

  // The same pixels as the subcommands typed by hand.
  const fs::path hand = dir / "hand";
  fs::create_directories(hand);
  for (int f = 1; f <= 3; ++f) {
    const fs::path d = hand / fmt::format("d{}.exr", f), n = hand / fmt::format("n{}.exr", f);
    ASSERT_EQ(
        run_crease({"diff", (dir / frame_path("plates/face.{:04}.exr", f)).string(),
                    (dir / "plates/neutral.exr").string(), "-o", d.string(), "--highpass", "4"})
            .code,
        0);
    ASSERT_EQ(run_crease({"apply", (dir / "plates/neutral.exr").string(), d.string(), "-o",
                          n.string(), "--mode", "rnm", "--strength", "0.5"})
                  .code,
              0);
    for (const auto& [mine, theirs] : {std::pair{detail(f), d}, std::pair{out(f), n}}) {
      const ImageFile a = read_image(mine), b = read_image(theirs);
      ASSERT_EQ(a.pixels.bounds(), b.pixels.bounds());
      for (int y = kWindow.y0; y < kWindow.y1; ++y)
        for (int x = kWindow.x0; x < kWindow.x1; ++x)
          for (int c = 0; c < 4; ++c)
            ASSERT_EQ(a.pixels.at(x, y, c), b.pixels.at(x, y, c)) << mine << " " << x << "," << y;
    }
  }
  // Each output records the subcommand's command line, as the step ran it.
  std::string stamp;
  for (const OIIO::ParamValue& p : read_image(out(2)).header.metadata)
    if (p.name().string() == "crease:command") stamp = p.get_string();
  EXPECT_EQ(stamp, fmt::format("crease apply --output={} --mode=rnm --strength=0.5 -- {} {}",
                               out(2).string(), (dir / "plates/neutral.exr").string(),
                               detail(2).string()));
}

TEST_F(CliRun, FinishedStepsAreSkippedAndForceRemakesThem) {
  ASSERT_EQ(run({"--frames", "1-3"}).code, 0);
  std::map<fs::path, ino_t> before;
  for (int f = 1; f <= 3; ++f) before[out(f)] = inode(out(f)), before[detail(f)] = inode(detail(f));

  RunResult r = run({"--frames", "1-3", "--resume"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(count(r.err, "skipped: its outputs exist"), 6u) << r;
  for (const auto& [path, ino] : before) EXPECT_EQ(inode(path), ino) << path;

  // A missing final output remakes that step only; a missing intermediate remakes what follows.
  fs::remove(out(2));
  fs::remove(detail(3));
  r = run({"--frames", "1-3"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(count(r.err, " done "), 3u) << r;
  EXPECT_NE(r.err.find("frame 2 applied (apply) done"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 2 detail (diff) skipped"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 3 detail (diff) done"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 3 applied (apply) done"), std::string::npos) << r;
  EXPECT_EQ(inode(out(1)), before[out(1)]);
  EXPECT_EQ(inode(detail(2)), before[detail(2)]);
  EXPECT_TRUE(fs::exists(out(3)));

  const std::map<fs::path, ino_t> remade{{out(1), inode(out(1))}, {detail(1), inode(detail(1))}};
  r = run({"--frames", "1-3", "--force"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(count(r.err, " done "), 6u) << r;
  for (const auto& [path, ino] : remade) EXPECT_NE(inode(path), ino) << path;

  r = run({"--frames", "1-3", "--force", "--resume"});
  EXPECT_EQ(r.code, 2) << r;
}

TEST_F(CliRun, ChunksAndRangesChooseFramesOfTheSet) {
  RunResult r = run({"--frames", "1-5", "--chunk", "2", "--task", "1"});
  ASSERT_EQ(r.code, 0) << r;
  for (int f = 1; f <= 5; ++f) EXPECT_EQ(fs::exists(out(f)), f == 3 || f == 4) << f;
  r = run({"--frames", "1,2,5", "--first=2", "--last", "5"});
  ASSERT_EQ(r.code, 0) << r;
  for (int f = 1; f <= 5; ++f) EXPECT_EQ(fs::exists(out(f)), f >= 2) << f;
  EXPECT_EQ(run({"--frames", "1-5", "--chunk", "2", "--task", "3"}).code, 2);
  EXPECT_EQ(run({"--frames", "1-5", "--chunk", "2"}).code, 2);
  EXPECT_EQ(run({"--frames", "1-5", "--first", "2"}).code, 2);
  EXPECT_EQ(run({"--frames", "1-5", "--first", "7", "--last", "9"}).code, 2);
}

TEST_F(CliRun, BadGraphsAreBadInputBeforeAnyWork) {
  const std::set<std::string> files = tree(dir.path());
  auto expect_bad = [&](const std::string& json, const std::vector<std::string>& args,
                        const std::vector<std::string>& needles) {
    write_text(graph, json);
    const RunResult r = run(args);
    EXPECT_EQ(r.code, 2) << r;
    for (const std::string& needle : needles)
      EXPECT_NE(r.err.find(needle), std::string::npos) << needle << "\n" << r;
    EXPECT_EQ(tree(dir.path()), files) << "something was written\n" << r;
  };
  const std::string detail_step =
      R"({"name": "detail", "op": "diff", "inputs": {"expression": "plates/face.####.exr",
          "neutral": "plates/neutral.exr"}, "outputs": {"output": "work/detail.####.exr"}})";
  auto graph_of = [](const std::string& steps) { return "{\"steps\": [" + steps + "]}"; };
  const std::vector<std::string> frames{"--frames", "1-3"};

  expect_bad(graph_of(R"({"name": "a", "op": "apply", "inputs": {"base": "b.####.exr",
      "diff": "plates/neutral.exr"}, "outputs": {"output": "a.####.exr"}},
      {"name": "b", "op": "apply", "inputs": {"base": "a.####.exr", "diff": "plates/neutral.exr"},
      "outputs": {"output": "b.####.exr"}})"),
             frames, {"graph.json", "cycle", "a (apply)", "b (apply)"});
  expect_bad(graph_of(R"({"name": "x", "op": "difff", "outputs": {"output": "x.####.exr"}})"),
             frames, {"graph.json", "steps[0].op", "difff", "not a Crease operation"});
  expect_bad(graph_of(R"({"name": "x", "op": "run", "outputs": {"output": "x.####.exr"}})"), frames,
             {"graph.json", "steps[0].op", "graphs do not nest"});
  expect_bad(
      graph_of(R"({"name": "x", "op": "diff", "inputs": {"expression":
      "plates/missing.####.exr", "neutral": "plates/neutral.exr"},
      "outputs": {"output": "x.####.exr"}})"),
      frames,
      {"graph.json", "steps[0].inputs.expression", "plates/missing.####.exr", "does not exist"});
  expect_bad(graph_of(detail_step), {"--frames", "1-3x"}, {"frame set", "1-3x"});
  expect_bad(graph_of(detail_step), {}, {"graph.json", "--frames"});
  expect_bad(graph_of(R"({"name": "x", "op": "diff", "inputs": {"expression":
      "plates/face.####.exr", "neutral": "plates/neutral.exr"}, "outputs": {"output": "x.exr"}})"),
             frames, {"graph.json", "steps[0].outputs.output", "no frame token"});
  expect_bad(graph_of(R"({"name": "x", "op": "diff", "inputs": {"expresion":
      "plates/face.####.exr"}, "outputs": {"output": "x.####.exr"}})"),
             frames, {"graph.json", "steps[0].inputs.expresion", "expression, neutral"});
  expect_bad(graph_of(R"({"name": "x", "op": "diff", "inputs": {"expression":
      "plates/face.####.exr", "neutral": "plates/neutral.exr"}, "outputs": {"output":
      "x.####.exr"}, "params": {"highpass": -2}})"),
             frames, {"graph.json", "steps[0]", "--highpass"});
  expect_bad(graph_of(R"({"name": "x", "op": "diff", "inputs": {"expression":
      "plates/face.####.exr"}, "outputs": {"output": "x.####.exr"}})"),
             frames, {"graph.json", "neutral"});
  expect_bad("{\"steps\": [", frames, {"graph.json:1"});
}

TEST_F(CliRun, AFailingFrameLeavesTheOthersDone) {
  write_text(dir / "plates/face.0002.exr", "not an image");
  const RunResult r = run({"--frames", "1-3"});
  EXPECT_EQ(r.code, 2) << r;  // the failure is the plate's: bad input
  EXPECT_NE(r.err.find("frame 2, step detail (diff)"), std::string::npos) << r;
  EXPECT_NE(r.err.find("face.0002.exr"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 2 applied (apply) not run: detail failed"), std::string::npos) << r;
  EXPECT_NE(r.err.find("1 of 3 frames unfinished: 2"), std::string::npos) << r;
  EXPECT_TRUE(fs::exists(out(1)));
  EXPECT_FALSE(fs::exists(out(2)));
  EXPECT_TRUE(fs::exists(out(3)));
  EXPECT_FALSE(test::has_temporary(dir / "out"));
  EXPECT_FALSE(test::has_temporary(dir / "work"));
}

TEST_F(CliRun, AFailedStepIsAFailureEvenWhereAnOldOutputExists) {
  ASSERT_EQ(run({"--frames", "1-2"}).code, 0);
  // --force: frame 2's plate is now broken; its old outputs exist but are not what the step
  // would make, so the run fails (it exited 0: "every output exists").
  const fs::file_time_type plate_time = fs::last_write_time(dir / "plates/face.0002.exr");
  write_text(dir / "plates/face.0002.exr", "not an image");
  RunResult r = run({"--frames", "1-2", "--force"});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("1 of 2 frames unfinished: 2"), std::string::npos) << r;

  // Without --force: the upstream step is redone (its output was removed) and the downstream
  // one fails (its input, the neutral, is broken but older than its output, so nothing else
  // would have asked for it to run): a failure, although the stale output is still there.
  test::write_rgba_exr(dir / "plates/face.0002.exr", normals(2), kWindow);
  fs::last_write_time(dir / "plates/face.0002.exr", plate_time);
  ASSERT_EQ(run({"--frames", "1-2", "--force"}).code, 0);
  const fs::file_time_type old = fs::last_write_time(out(1)) - std::chrono::hours(1);
  for (int f = 1; f <= 2; ++f) {
    fs::last_write_time(out(f), old);
    fs::last_write_time(detail(f), old);
  }
  const std::string neutral = file_bytes(dir / "plates/neutral.exr");
  write_text(dir / "plates/neutral.exr", neutral.substr(0, neutral.size() / 2));
  fs::last_write_time(dir / "plates/neutral.exr", old - std::chrono::hours(1));
  for (const char* plate : {"plates/face.0001.exr", "plates/face.0002.exr"})
    fs::last_write_time(dir / plate, old - std::chrono::hours(1));
  fs::remove(detail(1));
  r = run({"--frames", "1-2"});
  EXPECT_NE(r.code, 0) << r;
  EXPECT_NE(r.err.find("frame 1, step detail (diff)"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 2 detail (diff) skipped"), std::string::npos) << r;
  EXPECT_NE(r.err.find("1 of 2 frames unfinished: 1"), std::string::npos) << r;
  EXPECT_TRUE(fs::exists(out(1)));  // stale, and not counted as done

  // The neutral mended: the next run redoes frame 1's steps. An apply whose detail map is newer
  // than its output is redone although every output exists (make's rule).
  write_text(dir / "plates/neutral.exr", neutral);
  fs::last_write_time(dir / "plates/neutral.exr", old - std::chrono::hours(1));
  r = run({"--frames", "1-2"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("frame 1 detail (diff) done"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 1 applied (apply) done"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 2 applied (apply) skipped"), std::string::npos) << r;
  fs::last_write_time(detail(2), fs::last_write_time(out(2)) + std::chrono::seconds(5));
  r = run({"--frames", "1-2"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("frame 2 detail (diff) skipped"), std::string::npos) << r;
  EXPECT_NE(r.err.find("frame 2 applied (apply) done"), std::string::npos) << r;
}

// ---------------------------------------------------------------------------------------------
// Termination

/// `crease args...` started and left running; its stderr goes to `err`.
pid_t start_crease(const std::vector<std::string>& args, const fs::path& err) {
  std::vector<std::string> words{CREASE_EXE};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, CREASE_EXE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return spawned == 0 ? pid : -1;
}

int wait_status(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

/// Waits (up to 60 s) until process `pid` blocks SIGTERM in its main thread, which
/// stop_cleanly_on_termination_signals() does before any work: a signal sent earlier would meet
/// the default disposition (a loaded machine can take over a second to start the program).
bool wait_for_termination_handler(pid_t pid) {
  for (int i = 0; i < 600; ++i) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("SigBlk:", 0) == 0 &&
          (std::stoull(line.substr(7), nullptr, 16) >> (SIGTERM - 1) & 1))
        return true;
    ::usleep(100'000);
  }
  return false;
}

TEST(CliRunTermination, SigtermStopsTheRunByTheSignalLeavingNothing) {
  TempDir dir;
  // A render that takes minutes, then a step after it.
  write_text(dir / "cube.obj",
             "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\n"
             "v -1 1 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  write_text(dir / "scene.json", R"({"camera": {"eye": [0, 1, 4], "target": [0, 0, 0],
      "up": [0, 1, 0], "fov_deg": 40, "width": 64, "height": 48},
      "meshes": [{"obj": "cube.obj", "subdiv": {"scheme": "catmark", "level": 2},
                  "material": "m"}],
      "materials": {"m": {"type": "lambert", "albedo": [0.7, 0.6, 0.5]}},
      "lights": [{"type": "environment", "color": [0.2, 0.3, 0.4]}],
      "samples": 1048576, "max_depth": 8})");
  const fs::path graph = write_text(dir / "graph.json", R"({"steps": [
      {"name": "beauty", "op": "render", "inputs": {"scene": "scene.json"},
       "outputs": {"output": "beauty.exr"}},
      {"name": "copy", "op": "convert", "inputs": {"input": "beauty.exr"},
       "outputs": {"output": "copy.exr"}}]})");
  const pid_t pid = start_crease({"run", graph.string(), "--threads", "1"}, dir / "err.txt");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_termination_handler(pid));
  ::usleep(300'000);  // into the render, whose end is hours away at one thread
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const int status = wait_status(pid);
  const std::string err = file_bytes(dir / "err.txt");
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status) << "\n" << err;
  EXPECT_EQ(WTERMSIG(status), SIGTERM) << err;
  EXPECT_NE(err.find("stopped by SIGTERM"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "beauty.exr"));
  EXPECT_FALSE(fs::exists(dir / "copy.exr"));
  EXPECT_FALSE(test::has_temporary(dir.path())) << err;
}

TEST(CliRunTermination, SigtermRemovesTheTemporariesBeingWritten) {
  TempDir dir;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // The child: one thread so far, as at the start of main.
    stop_cleanly_on_termination_signals();
    AtomicOutput out(dir / "frame.exr", {});
    std::ofstream(out.temporary()) << "half a frame";
    (void)!::write(ready[1], "x", 1);
    for (;;) ::pause();
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ASSERT_TRUE(test::has_temporary(dir.path()));  // the write is under way
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const int status = wait_status(pid);
  ::close(ready[0]);
  ::close(ready[1]);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  EXPECT_FALSE(test::has_temporary(dir.path()));
  EXPECT_FALSE(fs::exists(dir / "frame.exr"));
}

// ---------------------------------------------------------------------------------------------
// Farm job files, run the way each engine runs them

/// Runs `command` through sh (as Slurm runs a batch script and OpenCue's RQD a layer's command)
/// with `env` added; returns its exit status.
int shell(const std::string& command, const std::string& env = "") {
  const int status = std::system((env + " " + command).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string xml_unescape(std::string text) {
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}})
    for (std::size_t at; (at = text.find(entity)) != std::string::npos;)
      text.replace(at, entity.size(), c);
  return text;
}

std::string between(const std::string& text, const std::string& open, const std::string& close) {
  const std::size_t a = text.find(open);
  if (a == std::string::npos) return {};
  const std::size_t b = text.find(close, a + open.size());
  return text.substr(a + open.size(), b - a - open.size());
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at; (at = text.find(from)) != std::string::npos;)
    text.replace(at, from.size(), to);
}

class CliFarm : public CliRun {
 protected:
  /// The local run's outputs, moved aside, for bitwise comparisons with the farm's.
  void run_locally() {
    ASSERT_EQ(run({"--frames", "1-5"}).code, 0);
    fs::rename(dir / "out", dir / "out.local");
    fs::rename(dir / "work", dir / "work.local");
    fs::create_directories(dir / "out");
    fs::create_directories(dir / "work");
  }
  void expect_same_as_local() {
    for (int f = 1; f <= 5; ++f)
      for (const fs::path& p : {out(f), detail(f)}) {
        ASSERT_TRUE(fs::exists(p)) << p;
        const fs::path local = fs::path(p.parent_path().string() + ".local") / p.filename();
        EXPECT_EQ(file_bytes(p), file_bytes(local)) << p;
      }
  }
  RunResult submit(const std::string& engine) {
    return run_crease({"farm", "submit", graph.string(), "--frames", "1-5", "--chunk", "2",
                       "--engine", engine, "--dry-run", "--out", (dir / "job").string(), "--name",
                       "shot"});
  }
};

TEST_F(CliFarm, SlurmScriptTasksMakeEveryFrame) {
  run_locally();
  const RunResult r = submit("slurm");
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_TRUE(r.out.empty()) << r;  // a dry run submits nothing, so prints no job id
  const fs::path script = dir / "job/shot.sbatch";
  ASSERT_TRUE(fs::exists(script)) << r;
  EXPECT_TRUE(fs::is_directory(dir / "job/logs"));
  EXPECT_NE(file_bytes(script).find("#SBATCH --array=0-2\n"), std::string::npos);
  for (int task = 0; task < 3; ++task)
    EXPECT_EQ(shell(fmt::format("bash '{}' > /dev/null 2>&1", script.string()),
                    fmt::format("SLURM_ARRAY_JOB_ID=5 SLURM_ARRAY_TASK_ID={} "
                                "SLURM_CPUS_PER_TASK=1",
                                task)),
              0)
        << task;
  expect_same_as_local();
}

TEST_F(CliFarm, OpenCueLayerCommandMakesEveryFrame) {
  run_locally();
  const RunResult r = submit("opencue");
  ASSERT_EQ(r.code, 0) << r;
  const std::string spec = file_bytes(dir / "job/shot.opencue.xml");
  EXPECT_EQ(between(spec, "<range>", "</range>"), "1-5");
  EXPECT_EQ(between(spec, "<chunk>", "</chunk>"), "2");
  const std::string command = xml_unescape(between(spec, "<cmd>", "</cmd>"));
  // OpenCue cuts the range into chunks and puts each chunk's first and last frame in.
  const std::vector<int> frames = parse_frame_set("1-5");
  for (long task = 0; task < 3; ++task) {
    const std::vector<int> chunk = chunk_frames(frames, 2, task);
    std::string line = command;
    replace_all(line, "#FRAME_START#", std::to_string(chunk.front()));
    replace_all(line, "#FRAME_END#", std::to_string(chunk.back()));
    EXPECT_EQ(shell(line + " 2> /dev/null", "CUE_THREADS=1"), 0) << line;
  }
  expect_same_as_local();
}

TEST_F(CliFarm, DeadlineArgumentsMakeEveryFrame) {
  run_locally();
  const RunResult r = submit("deadline");
  ASSERT_EQ(r.code, 0) << r;
  const std::string job_info = file_bytes(dir / "job/shot.job_info.job");
  const std::string plugin_info = file_bytes(dir / "job/shot.plugin_info.job");
  EXPECT_NE(job_info.find("Frames=1-5\n"), std::string::npos) << job_info;
  EXPECT_NE(job_info.find("ChunkSize=2\n"), std::string::npos) << job_info;
  EXPECT_NE(job_info.find("FailureDetectionTaskErrors=4\n"), std::string::npos) << job_info;
  const std::string executable = between(plugin_info, "Executable=", "\n");
  const std::string arguments = between(plugin_info, "Arguments=", "\n");
  EXPECT_EQ(executable, CREASE_EXE);
  const std::vector<int> frames = parse_frame_set("1-5");
  for (long task = 0; task < 3; ++task) {
    const std::vector<int> chunk = chunk_frames(frames, 2, task);
    std::string line = arguments;
    replace_all(line, "<STARTFRAME>", std::to_string(chunk.front()));
    replace_all(line, "<ENDFRAME>", std::to_string(chunk.back()));
    // The paths here hold no spaces, so the words are the space-separated parts.
    std::vector<std::string> words;
    std::istringstream split(line);
    for (std::string w; split >> w;) words.push_back(w);
    EXPECT_EQ(run_crease(words).code, 0) << line;
  }
  expect_same_as_local();
}

TEST_F(CliFarm, BadJobsAreBadInputBeforeAnyFileIsWritten) {
  write_text(graph, R"({"steps": [{"name": "x", "op": "difff", "outputs": {"o": "x.####.exr"}}]})");
  RunResult r = submit("slurm");
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("difff"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir / "job"));
  write_text(graph, kGraph);
  r = run_crease({"farm", "submit", graph.string(), "--frames", "1-5", "--chunk", "2", "--engine",
                  "deadline", "--out", (dir / "job").string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("--dry-run"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir / "job"));
  r = run_crease({"farm", "submit", graph.string(), "--frames", "1-5", "--chunk", "0"});
  EXPECT_EQ(r.code, 2) << r;
  r = run_crease({"farm", "status", "12; rm -rf /"});
  EXPECT_EQ(r.code, 2) << r;
}

TEST_F(CliFarm, ValuesNoEngineFileCanCarryAreBadInputBeforeAnyFileIsWritten) {
  auto submit_with = [&](const std::string& engine, const std::vector<std::string>& more) {
    std::vector<std::string> args{
        "farm", "submit",   graph.string(), "--frames",  "1-5",   "--chunk",
        "2",    "--engine", engine,         "--dry-run", "--out", (dir / "job").string()};
    args.insert(args.end(), more.begin(), more.end());
    return run_crease(args);
  };
  // A line break in --partition used to end its #SBATCH line and start a shell command.
  RunResult r = submit_with("slurm", {"--partition", "render\nrm -rf ~"});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("--partition 'render\\nrm -rf ~'"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir / "job"));
  // Cuebot and Deadline would put frame numbers in for their tokens in the executable's path.
  r = submit_with("opencue", {"--executable", "/opt/#FRAME_START#/crease"});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("'#FRAME_START#', which OpenCue would replace"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir / "job"));
  r = submit_with("deadline", {"--executable", "/opt/<STARTFRAME>/crease"});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("'<STARTFRAME>'"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir / "job"));
  // Every frame is checked before a job is submitted, so a job has a bound of frames.
  r = run_crease({"farm", "submit", graph.string(), "--frames", "1-10000000", "--chunk", "1000",
                  "--dry-run", "--out", (dir / "job").string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("10000000 frames; a job takes at most 1000000"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir / "job"));
  // A long value is cut in the message, not echoed whole (twice: the set and its bad item).
  const std::string junk = "1-5," + std::string(100'000, 'x');
  r = run_crease({"farm", "submit", graph.string(), "--frames", junk, "--chunk", "2"});
  EXPECT_EQ(r.code, 2) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("(100004 bytes)"), std::string::npos) << r.err.substr(0, 500);
}

TEST_F(CliFarm, SlurmJobFolderMayHoldSpacesAndPercentSigns) {
  run_locally();
  const fs::path folder = dir / "job 50% #1";
  const RunResult r = run_crease({"farm", "submit", graph.string(), "--frames", "1-5", "--chunk",
                                  "2", "--dry-run", "--out", folder.string(), "--name", "shot"});
  ASSERT_EQ(r.code, 0) << r;
  const std::string script = file_bytes(folder / "shot.sbatch");
  EXPECT_NE(script.find("#SBATCH --chdir=\"" + folder.string() + "\"\n"), std::string::npos)
      << script;
  EXPECT_NE(script.find("#SBATCH --output=\"" + (dir / "job 50%% #1").string() +
                        "/logs/%x-%A_%a.log\"\n"),
            std::string::npos)
      << script;
  for (int task = 0; task < 3; ++task)
    EXPECT_EQ(shell(fmt::format("bash '{}' > /dev/null 2>&1", (folder / "shot.sbatch").string()),
                    fmt::format("SLURM_ARRAY_JOB_ID=5 SLURM_ARRAY_TASK_ID={} "
                                "SLURM_CPUS_PER_TASK=1",
                                task)),
              0)
        << task;
  expect_same_as_local();
}

}  // namespace
}  // namespace crease
