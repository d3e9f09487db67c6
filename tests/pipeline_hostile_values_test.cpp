// SPDX-License-Identifier: Apache-2.0
// Hostile values in farm job files: every engine's file, read back by a parser that shares no
// code with the writer (Python's shlex for the Slurm script and OpenCue's command, Python's XML
// parser for OpenCue's spec, Key=Value lines and the CommandLine plugin's argument rules for
// Deadline), must hold each path exactly as given, or the writer must refuse the path (BadInput)
// before anything is written. A path is never allowed to add a line, a key or a command.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "cli/runtime/program.h"
#include "io/frame_set.h"
#include "pipeline/deadline_job.h"
#include "pipeline/farm_job.h"
#include "pipeline/opencue_job.h"
#include "pipeline/slurm_job.h"
#include "tests/expect_error.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::expect_bad_input;
using test::TempDir;
using test::write_text;

using Words = std::vector<std::string>;

/// A hostile graph path and whether each engine can write it intact (true) or must refuse it.
struct Hostile {
  std::string name, path;
  bool slurm, deadline, opencue;
};

std::vector<Hostile> hostile_paths() {
  // Long enough to hurt, short enough for shlex, which is quadratic in a word's length.
  const std::string long_name(100'000, 'a');
  return {
      {"newline", "/x/a\nrm -rf ~/graph.json", false, false, false},
      {"carriage return", "/x/a\rPreJobScript=/tmp/evil.py", false, false, false},
      {"tab and bell", "/x/a\tb\x07/graph.json", false, false, false},
      {"single quote", "/x/it's/graph.json", true, true, true},
      {"double quote", "/x/say \"hi\"/graph.json", true, false, true},
      {"command substitution", "/x/$(touch pwned)/graph.json", true, true, true},
      {"backticks", "/x/`touch pwned`/graph.json", true, true, true},
      {"semicolon", "/x/a;touch pwned/graph.json", true, true, true},
      {"spaces and ampersand", "/x/shot & co/graph.json", true, true, true},
      {"hash", "/x/#1 take/graph.json", true, true, true},
      {"OpenCue token", "/x/#FRAME_START#/graph.json", true, true, false},
      {"OpenCue job token", "/x/#JOB#/graph.json", true, true, false},
      {"Deadline token", "/x/<STARTFRAME>/graph.json", true, false, true},
      {"Deadline padded token", "/x/<ENDFRAME%4>/graph.json", true, false, true},
      {"Deadline quote token", "/x/<QUOTE>/graph.json", true, false, true},
      {"printf frame token", "/x/%d/graph.json", true, true, true},
      {"padded printf frame token", "/x/%04d/graph.json", true, true, true},
      {"XML markup", "/x/<a href='&amp;'>/graph.json", true, true, true},
      {"not UTF-8", "/x/\xff\xfe\xc3/graph.json", true, false, false},
      {"UTF-8", "/x/\xc3\xa9t\xc3\xa9 \xe6\x97\xa5/graph.json", true, true, true},
      {"long", "/x/" + long_name + "/graph.json", true, true, true},
  };
}

FarmJob job_at(const TempDir& dir, const std::string& graph) {
  FarmJob job;
  job.name = "crease-shot";
  job.executable = dir / "bin/fake-crease";
  job.graph = graph;
  job.frames = parse_frame_set("1-20");
  job.chunk = 5;
  job.max_retries = 2;
  job.partition = "render";
  job.folder = dir / "job";
  return job;
}

/// Words for a failure message, each cut to 80 bytes: some are 10 MB.
std::string shown(const Words& words) {
  std::string text;
  for (const std::string& w : words) {
    text += '[';
    text.append(w, 0, 80);
    text += w.size() > 80 ? "...] " : "] ";
  }
  return text;
}

#define EXPECT_WORDS(actual, expected) \
  EXPECT_TRUE((actual) == (expected)) << shown(actual) << "\n  expected " << shown(expected)

std::string unhex(const std::string& word) {
  std::string bytes;
  for (std::size_t i = 1; i + 1 < word.size(); i += 2)
    bytes += char(std::stoi(word.substr(i, 2), nullptr, 16));
  return bytes;
}

/// Runs a reader in tests/farm on `file`: its output as (label, words) lines.
std::vector<std::pair<std::string, Words>> read_with(const std::string& reader,
                                                     const fs::path& file) {
  const ProgramResult r = run_program(
      {CREASE_PYTHON3, std::string(CREASE_SOURCE_DIR) + "/tests/farm/" + reader, file.string()});
  EXPECT_TRUE(r.started) << "python3 could not be started: " << r.err;
  EXPECT_EQ(r.status, 0) << reader << " could not read " << file << ": " << r.err;
  std::vector<std::pair<std::string, Words>> lines;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string label;
    fields >> label;
    Words words;
    for (std::string w; fields >> w;) words.push_back(unhex(w));
    lines.emplace_back(label, words);
  }
  return lines;
}

struct SlurmReading {
  std::vector<Words> directives, commands;
};

SlurmReading read_slurm(const TempDir& dir, const FarmJob& job) {
  const fs::path file = write_text(dir / "job.sbatch", slurm_batch_script(job));
  SlurmReading reading;
  for (auto& [label, words] : read_with("read_slurm_script.py", file))
    (label == "directive" ? reading.directives : reading.commands).push_back(words);
  return reading;
}

TEST(HostileValues, SlurmScriptHoldsEachPathAsOneWordAndNoOtherCommand) {
  TempDir dir;
  const SlurmReading benign = read_slurm(dir, job_at(dir, "/x/graph.json"));
  ASSERT_GT(benign.commands.size(), 5u);
  for (const Hostile& hostile : hostile_paths()) {
    SCOPED_TRACE(hostile.name);
    const FarmJob job = job_at(dir, hostile.path);
    if (!hostile.slurm) {
      expect_bad_input([&] { slurm_batch_script(job); }, {"the graph path", "control character"});
      continue;
    }
    const SlurmReading reading = read_slurm(dir, job);
    ASSERT_EQ(reading.directives.size(), benign.directives.size());
    for (std::size_t i = 0; i < benign.directives.size(); ++i)
      EXPECT_WORDS(reading.directives[i], benign.directives[i]);
    ASSERT_EQ(reading.commands.size(), benign.commands.size());
    for (std::size_t i = 0; i < reading.commands.size(); ++i) {
      Words expected = benign.commands[i];
      if (expected.size() > 2 && expected[0] == job.executable.string())
        expected[2] = hostile.path;  // `crease run GRAPH ...`: the path, whole, as one word
      EXPECT_WORDS(reading.commands[i], expected) << i;
    }
  }
}

TEST(HostileValues, SlurmDirectivesHoldHostileFoldersAndPartitions) {
  TempDir dir;
  for (const char* folder :
       {"/jobs/shot & co", "/jobs/it's \"here\"", "/jobs/#1 %j %% take", "/jobs/$(x)"}) {
    SCOPED_TRACE(folder);
    FarmJob job = job_at(dir, "/x/graph.json");
    job.folder = folder;
    job.partition = "it's a \"partition\" #2";
    std::string log_folder;  // sbatch reads %% in --output as one %
    for (char c : std::string(folder))
      log_folder += c == '%' ? std::string("%%") : std::string(1, c);
    const SlurmReading reading = read_slurm(dir, job);
    std::vector<std::string> directives;
    for (const Words& words : reading.directives) {
      ASSERT_EQ(words.size(), 1u);  // one option per line, never split
      directives.push_back(words[0]);
    }
    EXPECT_EQ(directives,
              (std::vector<std::string>{
                  "--job-name=crease-shot", "--array=0-3",
                  "--output=" + log_folder + "/logs/%x-%A_%a.log", "--open-mode=append",
                  "--requeue", "--chdir=" + std::string(folder), "--partition=" + job.partition}));
  }
  FarmJob job = job_at(dir, "/x/graph.json");
  job.partition = "render\nrm -rf ~";
  expect_bad_input([&] { slurm_batch_script(job); }, {"--partition", "control character"});
  job.partition = "render,hetjob";  // sbatch would read it as another component of the job
  expect_bad_input([&] { slurm_batch_script(job); }, {"--partition", "hetjob"});
  job.partition = "render";
  job.folder = "/jobs/a\\b";  // a backslash turns off every % pattern of --output
  expect_bad_input([&] { slurm_batch_script(job); }, {"job folder", "backslash"});
}

/// Runs the script as array task 1 would, against a stand-in crease that writes its arguments,
/// one per line, to crease.args.
std::string run_task_arguments(const TempDir& dir, const FarmJob& job) {
  fs::create_directories(dir / "bin");
  write_text(dir / "bin/fake-crease", fmt::format("#!/bin/sh\nprintf '%s\\n' \"$@\" > '{}'\n",
                                                  (dir / "crease.args").string()));
  fs::permissions(dir / "bin/fake-crease", fs::perms::owner_all);
  const fs::path script = write_text(dir / "task.sbatch", slurm_batch_script(job));
  fs::remove(dir / "crease.args");
  const int status = std::system(fmt::format("cd '{}' && env -i PATH=/usr/bin:/bin "
                                             "SLURM_ARRAY_JOB_ID=7 SLURM_ARRAY_TASK_ID=1 bash '{}' "
                                             "> /dev/null 2>&1",
                                             dir.path().string(), script.string())
                                     .c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  std::ifstream in(dir / "crease.args", std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(HostileValues, SlurmTaskRunsTheHostilePathAndNothingElse) {
  TempDir dir;
  // Linux takes arguments up to 128 KiB (MAX_ARG_STRLEN), so no task could run a longer path.
  for (const std::string& path : {std::string("/x/'; touch pwned; '$(touch pwned)`touch pwned`"),
                                  "/x/" + std::string(100'000, 'b') + "/graph.json"}) {
    const std::string args = run_task_arguments(dir, job_at(dir, path));
    EXPECT_TRUE(args.rfind("run\n" + path + "\n--frames\n1-20\n", 0) == 0) << args.substr(0, 200);
    EXPECT_FALSE(fs::exists(dir / "pwned"));
  }
  // A line break in the path used to end the script's comment line and run the rest as a command.
  const std::optional<Error> refused =
      test::error_of([&] { run_task_arguments(dir, job_at(dir, "/x/a\ntouch pwned\n.json")); });
  EXPECT_TRUE(refused && refused->kind() == ErrorKind::BadInput);
  EXPECT_FALSE(fs::exists(dir / "pwned"));
}

/// Deadline's info files as Deadline reads them: a line per key (CR, LF and CRLF all end one),
/// the key before the first '='.
std::multimap<std::string, std::string> key_values(const std::string& text) {
  std::multimap<std::string, std::string> values;
  std::string line;
  auto flush = [&] {
    if (line.empty()) return;
    const std::size_t eq = line.find('=');
    values.emplace(line.substr(0, eq), eq == std::string::npos ? "" : line.substr(eq + 1));
    line.clear();
  };
  for (char c : text) {
    if (c == '\n' || c == '\r')
      flush();
    else
      line += c;
  }
  flush();
  return values;
}

std::vector<std::string> keys_of(const std::multimap<std::string, std::string>& values) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : values) keys.push_back(key);
  return keys;
}

/// The CommandLine plugin's Arguments split into words as .NET splits a command line
/// (ProcessStartInfo.Arguments): blanks separate words outside double quotes; 2n backslashes
/// before a double quote are n backslashes and the quote opens or closes, 2n+1 are n and a
/// literal quote; other backslashes are themselves.
Words dotnet_words(const std::string& line) {
  Words words;
  std::string word;
  bool quoted = false, in_word = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '\\') {
      std::size_t n = 0;
      while (i + n < line.size() && line[i + n] == '\\') ++n;
      if (i + n < line.size() && line[i + n] == '"') {
        word.append(n / 2, '\\');
        if (n % 2 == 1) word += '"';
        i += n - (n % 2 == 1 ? 0 : 1);
      } else {
        word.append(n, '\\');
        i += n - 1;
      }
      in_word = true;
    } else if (c == '"') {
      quoted = !quoted;
      in_word = true;
    } else if ((c == ' ' || c == '\t') && !quoted) {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(word);
  return words;
}

TEST(HostileValues, DeadlineFilesHoldEachPathInTheirOwnKeysOnly) {
  TempDir dir;
  std::vector<Hostile> cases = hostile_paths();
  cases.push_back({"10 MB", "/x/" + std::string(10 << 20, 'c') + "/graph.json", true, true, true});
  cases.push_back({"quoted word ending in a backslash", "/x/a b\\", true, false, true});
  for (const Hostile& hostile : cases) {
    SCOPED_TRACE(hostile.name);
    const FarmJob job = job_at(dir, hostile.path);
    if (!hostile.deadline) {
      expect_bad_input([&] { deadline_job_files(job); }, {"the graph path"});
      continue;
    }
    const DeadlineFiles files = deadline_job_files(job);
    const auto job_info = key_values(files.job_info);
    const auto plugin_info = key_values(files.plugin_info);
    EXPECT_EQ(keys_of(job_info), (std::vector<std::string>{
                                     "ChunkSize", "Comment", "FailureDetectionTaskErrors", "Frames",
                                     "Name", "OverrideTaskFailureDetection", "Plugin"}));
    EXPECT_EQ(keys_of(plugin_info),
              (std::vector<std::string>{"Arguments", "Executable", "ShellExecute",
                                        "SingleFramesOnly", "StartupDirectory"}));
    EXPECT_TRUE(job_info.find("Comment")->second.find(hostile.path) != std::string::npos);
    EXPECT_EQ(plugin_info.find("ShellExecute")->second, "False");
    // Deadline puts the chunk's frames in for its tokens; the path must not change with them.
    std::string arguments = plugin_info.find("Arguments")->second;
    for (const auto& [token, frame] : {std::pair{"<STARTFRAME>", "1"}, {"<ENDFRAME>", "5"}})
      arguments.replace(arguments.find(token), std::string(token).size(), frame);
    EXPECT_FALSE(std::regex_search(arguments, std::regex("<[A-Za-z0-9_%]+>")))
        << "a token is left for Deadline to replace";
    EXPECT_WORDS(dotnet_words(arguments),
                 (Words{"run", hostile.path, "--frames", "1-20", "--first=1", "--last=5"}));
  }
}

TEST(HostileValues, OpenCueSpecIsXmlWhoseCommandHoldsEachPath) {
  TempDir dir;
  for (const Hostile& hostile : hostile_paths()) {
    SCOPED_TRACE(hostile.name);
    const FarmJob job = job_at(dir, hostile.path);
    const OpenCueOwner owner{"feature", "sh<010> & \"co\"", "ana's"};
    if (!hostile.opencue) {
      expect_bad_input([&] { opencue_job_spec(job, owner); }, {"the graph path"});
      continue;
    }
    const fs::path file = write_text(dir / "job.opencue.xml", opencue_job_spec(job, owner));
    const auto lines = read_with("read_opencue_spec.py", file);
    ASSERT_EQ(lines.size(), 5u);
    EXPECT_EQ(lines[0].second, Words{"feature"});
    EXPECT_EQ(lines[1].second, Words{owner.shot});
    EXPECT_EQ(lines[2].second, Words{owner.user});
    EXPECT_EQ(lines[3].second, Words{"crease-shot"});
    EXPECT_EQ(lines[4].first, "command");
    EXPECT_WORDS(lines[4].second,
                 (Words{job.executable.string(), "run", hostile.path, "--frames", "1-20",
                        "--first=1", "--last=5", "--threads", "${CUE_THREADS:-0}"}));
  }
  FarmJob job = job_at(dir, "/x/graph.json");
  expect_bad_input(
      [&] {
        opencue_job_spec(job, {"feature", "sh010\n<x/>", "ana"});
      },
      {"--shot", "control character"});
  expect_bad_input(
      [&] {
        opencue_job_spec(job, {"feature", "sh010", "\xef\xbf\xbe"});
      },
      {"--user", "U+FFFE"});
}

TEST(HostileValues, MessagesCutLongValuesAndShowControlCharacters) {
  TempDir dir;
  const std::string huge = "/x/\n" + std::string(10 << 20, 'd');
  std::string message;
  try {
    slurm_batch_script(job_at(dir, huge));
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_LT(message.size(), 600u) << message.substr(0, 600);
  EXPECT_NE(message.find("'/x/\\nddd"), std::string::npos) << message.substr(0, 600);
  EXPECT_NE(message.find(fmt::format("({} bytes)", huge.size())), std::string::npos) << message;
}

}  // namespace
}  // namespace crease
