// SPDX-License-Identifier: Apache-2.0
#include "pipeline/farm_job.h"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "pipeline/frame_chunks.h"

namespace crease {

std::size_t FarmJob::task_count() const {
  return chunk_count(frames.size(), chunk);
}

namespace {

std::vector<std::string> run_command(const FarmJob& job) {
  return {job.executable.string(), "run", job.graph.string(), "--frames",
          frame_set_text(job.frames)};
}

void add_threads(std::vector<std::string>& words, const std::string& threads) {
  if (threads.empty()) return;
  words.push_back("--threads");
  words.push_back(threads);
}

}  // namespace

std::vector<std::string> task_command_by_index(const FarmJob& job, const std::string& index,
                                               const std::string& threads) {
  std::vector<std::string> words = run_command(job);
  words.insert(words.end(), {"--chunk", std::to_string(job.chunk), "--task", index});
  add_threads(words, threads);
  return words;
}

std::vector<std::string> task_command_by_range(const FarmJob& job, const std::string& first,
                                               const std::string& last,
                                               const std::string& threads) {
  std::vector<std::string> words = run_command(job);
  // `=` keeps a negative frame a value rather than an option.
  words.insert(words.end(), {"--first=" + first, "--last=" + last});
  add_threads(words, threads);
  return words;
}

bool plain_shell_word(std::string_view word) {
  return !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("/._-+=:,@%").find(c) != std::string_view::npos;
  });
}

std::string shell_quote(const std::string& word) {
  if (plain_shell_word(word)) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string shell_command(const std::vector<std::string>& words,
                          const std::vector<std::string>& expanded) {
  std::string line;
  for (const std::string& word : words) {
    if (!line.empty()) line += ' ';
    const bool keep = std::find(expanded.begin(), expanded.end(), word) != expanded.end();
    line += keep ? word : shell_quote(word);
  }
  return line;
}

}  // namespace crease
