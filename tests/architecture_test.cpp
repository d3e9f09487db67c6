// SPDX-License-Identifier: Apache-2.0
// The include directions of docs/architecture.md ("Allowed includes") against every
// `#include "…"` in the repository: each include between two modules must be allowed by the
// table, each allowed direction must be used by some file (so the table and its picture claim no
// more than the code does), the table must have no cycle, and nothing outside tests/ and bench/
// may include them.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

const fs::path kSource = CREASE_SOURCE_DIR;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// module → the modules it may include, from the table under "## Allowed includes".
std::map<std::string, std::set<std::string>> allowed_table() {
  std::map<std::string, std::set<std::string>> table;
  std::istringstream doc(read_text(kSource / "docs" / "architecture.md"));
  bool in_section = false;
  const std::regex name("`([^`]+)`");
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Allowed includes";
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    // | `module` | holds | may include |
    std::vector<std::string> cells;
    std::size_t start = 1;
    for (std::size_t bar; (bar = line.find('|', start)) != std::string::npos; start = bar + 1)
      cells.push_back(line.substr(start, bar - start));
    if (cells.size() != 3) {
      ADD_FAILURE() << "docs/architecture.md: a row without three cells: " << line;
      continue;
    }
    std::smatch m;
    if (!std::regex_search(cells[0], m, name)) continue;
    std::set<std::string>& may = table[m[1]];
    for (std::sregex_iterator it(cells[2].begin(), cells[2].end(), name), end; it != end; ++it)
      may.insert((*it)[1]);
  }
  return table;
}

/// The module of a repository path: the deepest folder named in the table, or "tests"/"bench".
std::string module_of(const std::string& path,
                      const std::map<std::string, std::set<std::string>>& table) {
  for (const char* free : {"tests", "bench"})
    if (path.rfind(std::string(free) + "/", 0) == 0) return free;
  std::string best;
  for (const auto& [module, may] : table) {
    const std::string folder = module + "/";
    if (path.rfind(folder, 0) == 0 && path.find('/', folder.size()) == std::string::npos &&
        module.size() > best.size())
      best = module;
  }
  return best;
}

struct Include {
  std::string file, target;
  int line;
};

// Every #include "…" of the top-level folders the table's modules are in, and of tests/ and
// bench/.
std::vector<Include> repository_includes(
    const std::map<std::string, std::set<std::string>>& table) {
  std::vector<Include> includes;
  const std::regex quoted(R"(^\s*#\s*include\s+"([^"]+)\")");
  std::set<std::string> tops{"tests", "bench"};
  for (const auto& [module, may] : table) tops.insert(module.substr(0, module.find('/')));
  for (const std::string& top : tops) {
    if (!fs::exists(kSource / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(kSource / top)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      const std::string file = fs::relative(entry.path(), kSource).generic_string();
      std::istringstream text(read_text(entry.path()));
      int n = 0;
      for (std::string line; std::getline(text, line);) {
        ++n;
        std::smatch m;
        if (std::regex_search(line, m, quoted)) includes.push_back({file, m[1], n});
      }
    }
  }
  return includes;
}

TEST(Architecture, TableNamesEachSourceFolder) {
  const auto table = allowed_table();
  ASSERT_GE(table.size(), 10u) << "docs/architecture.md has no \"Allowed includes\" table";
  for (const auto& [module, may] : table) {
    EXPECT_TRUE(fs::is_directory(kSource / module)) << module << " is not a folder";
    for (const std::string& m : may)
      EXPECT_TRUE(table.count(m)) << module << " may include " << m << ", which has no row";
  }
}

TEST(Architecture, EveryFolderOfSourcesIsInTheTable) {
  const auto table = allowed_table();
  for (const auto& top : fs::directory_iterator(kSource)) {
    const std::string name = top.path().filename().string();
    if (!top.is_directory() || name.rfind("build", 0) == 0 || name[0] == '.') continue;
    for (const auto& entry : fs::recursive_directory_iterator(top.path())) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      const std::string file = fs::relative(entry.path(), kSource).generic_string();
      EXPECT_FALSE(module_of(file, table).empty())
          << file << " is in no module of docs/architecture.md, so its includes go unchecked";
    }
  }
}

TEST(Architecture, EveryIncludeIsAllowedAndEveryAllowedDirectionIsUsed) {
  const auto table = allowed_table();
  std::set<std::pair<std::string, std::string>> used;
  const std::vector<Include> includes = repository_includes(table);
  ASSERT_GT(includes.size(), 500u);
  for (const Include& i : includes) {
    const std::string from = module_of(i.file, table), to = module_of(i.target, table);
    ASSERT_FALSE(from.empty()) << i.file << " is in no module of docs/architecture.md";
    if (to.empty()) {
      ADD_FAILURE() << i.file << ":" << i.line << ": includes \"" << i.target
                    << "\", which is in no module of docs/architecture.md";
      continue;
    }
    if (to == "tests" || to == "bench") {
      EXPECT_TRUE(from == "tests" || from == "bench")
          << i.file << ":" << i.line << ": " << from << " includes " << i.target;
      continue;
    }
    if (from == to || from == "tests" || from == "bench") continue;
    if (table.at(from).count(to))
      used.insert({from, to});
    else
      ADD_FAILURE() << i.file << ":" << i.line << ": " << from << " includes " << i.target << " ("
                    << to << "), which docs/architecture.md does not allow";
  }
  for (const auto& [module, may] : table)
    for (const std::string& m : may)
      EXPECT_TRUE(used.count({module, m}))
          << "docs/architecture.md allows " << module << " to include " << m
          << ", but no file does: drop it from the table and the picture";
}

TEST(Architecture, TableHasNoCycle) {
  const auto table = allowed_table();
  // Kahn's algorithm: repeatedly remove modules that include nothing left.
  std::map<std::string, std::set<std::string>> left = table;
  bool removed = true;
  while (removed && !left.empty()) {
    removed = false;
    for (auto it = left.begin(); it != left.end();) {
      bool leaf = true;
      for (const std::string& m : it->second) leaf = leaf && !left.count(m);
      if (leaf) {
        it = left.erase(it);
        removed = true;
      } else {
        ++it;
      }
    }
  }
  std::string cycle;
  for (const auto& [module, may] : left) cycle += " " + module;
  EXPECT_TRUE(left.empty()) << "these modules include each other in a cycle:" << cycle;
}

}  // namespace
