// SPDX-License-Identifier: Apache-2.0
#pragma once

// Runs the built `crease` program (CREASE_EXE) as users and scripts do: posix_spawn, no shell.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace crease::test {

struct RunResult {
  int code = -1;  ///< exit status; 128 + signal when killed by one
  std::string out, err;
};

inline std::ostream& operator<<(std::ostream& os, const RunResult& r) {
  return os << "exit " << r.code << "\n--- stdout ---\n" << r.out << "--- stderr ---\n" << r.err;
}

namespace detail {

// An unlinked temporary file to capture one stream into.
inline int capture_file() {
  char name[] = "/tmp/crease-cli-test-XXXXXX";
  int fd = ::mkostemp(name, O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("mkostemp failed");
  ::unlink(name);
  return fd;
}

inline std::string read_all(int fd) {
  std::string text;
  ::lseek(fd, 0, SEEK_SET);
  char buffer[4096];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, std::size_t(n));
  ::close(fd);
  return text;
}

}  // namespace detail

/// Runs `crease args...` with stdin from /dev/null and stdout, stderr captured (files, so neither
/// is a terminal). The environment is the test's, minus $OCIO: expectations use the shipped config.
inline RunResult run_crease(const std::vector<std::string>& args) {
  std::vector<std::string> argv_text{CREASE_EXE};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OCIO=", 5) != 0) envp.push_back(*e);
  envp.push_back(nullptr);

  int out = detail::capture_file(), err = detail::capture_file();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err, STDERR_FILENO);
  pid_t pid = 0;
  int spawned = ::posix_spawn(&pid, CREASE_EXE, &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  RunResult run;
  if (spawned != 0) {
    ::close(out);
    ::close(err);
    run.err = std::string("posix_spawn failed: ") + std::strerror(spawned);
    return run;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.out = detail::read_all(out);
  run.err = detail::read_all(err);
  return run;
}

/// Writes `text` to `path` as is, creating its folder.
inline std::filesystem::path write_text(const std::filesystem::path& path,
                                        const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// True when `folder` holds an output's temporary (a command that failed left it behind).
inline bool has_temporary(const std::filesystem::path& folder) {
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().filename().string().find(".crease-tmp") != std::string::npos) return true;
  return false;
}

/// `crease args` must fail with exit 2 and a message holding every needle, leaving no output
/// and no temporary beside it.
inline void expect_bad_input(const std::vector<std::string>& args,
                             const std::filesystem::path& output,
                             const std::vector<std::string>& needles) {
  RunResult r = run_crease(args);
  EXPECT_EQ(r.code, 2) << r;
  for (const std::string& needle : needles)
    EXPECT_NE(r.err.find(needle), std::string::npos) << "'" << needle << "' not in\n" << r;
  EXPECT_FALSE(std::filesystem::exists(output)) << r;
  EXPECT_FALSE(has_temporary(output.parent_path())) << r;
}

}  // namespace crease::test
