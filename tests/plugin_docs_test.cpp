// SPDX-License-Identifier: Apache-2.0
// docs/openfx.md against the bundle: for every effect the bundle exports, the document's
// section names its identifier and version, quotes its description, and its input and parameter
// tables list exactly the clips and parameters the effect declares, cell for cell (defaults,
// ranges, choices, labels, hints), in the order a host shows them.
// CREASE_PRINT_OPENFX_TABLES=1 prints the sections as the bundle declares them.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "plugin/abi/ofx_image_effect.h"
#include "plugin/abi/ofx_param.h"
#include "tests/ofx_host/test_host.h"

namespace crease {
namespace {
using namespace test::ofx_host;

constexpr const char* kDoc = CREASE_SOURCE_DIR "/docs/openfx.md";

std::string number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

std::string numbers(const std::vector<double>& v) {
  std::vector<std::string> items;
  for (double x : v) items.push_back(number(x));
  return joined(items);
}

std::string without_prefix(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0 ? s.substr(prefix.size()) : s;
}

std::string yes_no(bool b) {
  return b ? "yes" : "no";
}

// The cells of a parameter's row: name, label, type, default, range, choices, hint.
std::vector<std::string> param_row(const DeclaredParam& p) {
  std::string type = without_prefix(p.type, "OfxParamType"), value = numbers(p.value);
  if (p.type == kOfxParamTypeBoolean) value = !p.value.empty() && p.value[0] != 0 ? "on" : "off";
  if (p.type == kOfxParamTypeChoice && !p.value.empty() && p.value[0] >= 0 &&
      std::size_t(p.value[0]) < p.options.size())
    value = p.options[std::size_t(p.value[0])];
  if (p.type == kOfxParamTypeString) {
    if (p.string_mode == kOfxParamStringIsFilePath) type += " (file path)";
    value = p.text.empty() ? "(empty)" : p.text;
  }
  if (p.type == kOfxParamTypeDouble2D && p.double_type == kOfxParamDoubleTypeXY) type += " (XY)";
  std::string range;
  if (!p.min.empty() && !p.max.empty()) {
    range = number(p.min[0]) + " to " + number(p.max[0]);
    if (!p.display_min.empty() && !p.display_max.empty())
      range += " (slider " + number(p.display_min[0]) + " to " + number(p.display_max[0]) + ")";
  }
  return {"`" + p.name + "`", p.label, type, value, range, joined(p.options), p.hint};
}

std::vector<std::string> clip_row(const DeclaredClip& c) {
  std::vector<std::string> components;
  for (const std::string& s : c.components)
    components.push_back(without_prefix(s, "OfxImageComponent"));
  return {c.name, joined(components), yes_no(c.optional), yes_no(c.mask), yes_no(c.tiles)};
}

std::string table_line(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const std::string& c : cells) line += " " + c + " |";
  return line;
}

const std::vector<std::string> kParamHeader{"parameter", "label",   "type", "default",
                                            "range",     "choices", "hint"};
const std::vector<std::string> kClipHeader{"clip", "components", "optional", "mask", "tiles"};

std::string version(const PluginDeclaration& d) {
  return std::to_string(d.version_major) + "." + std::to_string(d.version_minor);
}

// What docs/openfx.md says of an effect: the section under "### <label>".
struct Section {
  bool found = false;
  std::string text;
  std::vector<std::vector<std::string>> clips, params;  ///< table rows, cells trimmed
};

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 1;
  while (start < line.size()) {
    const std::size_t end = line.find('|', start);
    if (end == std::string::npos) break;
    std::string cell = line.substr(start, end - start);
    const std::size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    start = end + 1;
  }
  return cells;
}

Section section(const std::string& doc, const std::string& label) {
  Section s;
  std::istringstream in(doc);
  std::vector<std::vector<std::string>>* table = nullptr;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) {
      if (s.found) break;
      s.found = line == "### " + label;
      continue;
    }
    if (!s.found) continue;
    s.text += line + "\n";
    if (line.rfind("|", 0) != 0) {
      table = nullptr;
      continue;
    }
    const std::vector<std::string> cells = cells_of(line);
    if (cells == kParamHeader) {
      table = &s.params;
    } else if (cells == kClipHeader) {
      table = &s.clips;
    } else if (table && !cells.empty() && cells[0].find_first_not_of("-:") != std::string::npos) {
      table->push_back(cells);
    }
  }
  return s;
}

std::string read_doc() {
  std::ifstream in(kDoc);
  EXPECT_TRUE(in) << "cannot read " << kDoc;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<PluginDeclaration> declarations() {
  std::vector<PluginDeclaration> all;
  for (const std::string& id : bundle_plugins()) {
    all.push_back(declare_plugin(id));
    EXPECT_EQ(all.back().status, 0) << id << ": " << all.back().failed_action;
  }
  return all;
}

// Rows by their first cell; the order of the first cells.
void expect_rows(const std::string& what, const std::vector<std::vector<std::string>>& expected,
                 const std::vector<std::vector<std::string>>& documented,
                 const std::vector<std::string>& header) {
  std::map<std::string, const std::vector<std::string>*> doc_rows;
  std::vector<std::string> doc_order, bundle_order;
  for (const auto& row : documented) {
    doc_rows[row[0]] = &row;
    doc_order.push_back(row[0]);
  }
  std::map<std::string, bool> declared;
  for (const auto& row : expected) {
    declared[row[0]] = true;
    bundle_order.push_back(row[0]);
    auto it = doc_rows.find(row[0]);
    if (it == doc_rows.end()) {
      ADD_FAILURE() << what << ": " << row[0] << " is declared but not in " << kDoc
                    << "; its row:\n"
                    << table_line(row);
      continue;
    }
    const std::vector<std::string>& doc = *it->second;
    ASSERT_EQ(doc.size(), header.size()) << what << ": " << table_line(doc);
    for (std::size_t c = 1; c < header.size(); ++c)
      EXPECT_EQ(doc[c], row[c]) << what << ": " << row[0] << "'s " << header[c] << " in " << kDoc;
  }
  for (const std::string& name : doc_order)
    EXPECT_TRUE(declared.count(name))
        << what << ": " << kDoc << " lists " << name << ", which the bundle does not declare";
  EXPECT_EQ(doc_order, bundle_order) << what << ": the rows are not in the declared order";
}

TEST(OpenFxDoc, EveryEffectHasASectionWithItsIdentifierVersionAndDescription) {
  const std::string doc = read_doc();
  const std::vector<PluginDeclaration> all = declarations();
  EXPECT_EQ(all.size(), 6u);
  for (const PluginDeclaration& d : all) {
    const Section s = section(doc, d.label);
    ASSERT_TRUE(s.found) << kDoc << " has no section '### " << d.label << "'";
    const std::string id = "`" + d.identifier + "`, version " + version(d);
    EXPECT_NE(s.text.find(id), std::string::npos) << d.label << ": expected '" << id << "'";
    EXPECT_NE(s.text.find("> " + d.description), std::string::npos)
        << d.label << ": expected the description quoted:\n> " << d.description;
  }
}

// The section "What every effect declares" holds for every effect.
TEST(OpenFxDoc, WhatEveryEffectDeclaresHoldsForEach) {
  const std::string doc = read_doc();
  for (const char* row :
       {"| label, short label | `<Label>`, the name in words; long label `Crease <Label>`; "
        "grouping `Crease` |",
        "| contexts | General; Filter too for an effect with one main input, the clip `Source`",
        "| pixel depths | byte, short, half, float"})
    EXPECT_NE(doc.find(row), std::string::npos) << kDoc << " lacks the row " << row;
  for (const PluginDeclaration& d : declarations()) {
    std::string words = d.label;
    std::erase(words, ' ');
    EXPECT_EQ(d.identifier, "org.crease." + words);
    EXPECT_EQ(d.grouping, "Crease") << d.label;
    const bool source = std::any_of(d.clips.begin(), d.clips.end(), [](const DeclaredClip& c) {
      return c.name == kOfxImageEffectSimpleSourceClipName;
    });
    std::vector<std::string> contexts{kOfxImageEffectContextGeneral};
    if (source) contexts.push_back(kOfxImageEffectContextFilter);
    EXPECT_EQ(d.contexts, contexts) << d.label;
    EXPECT_EQ(d.depths, (std::vector<std::string>{kOfxBitDepthByte, kOfxBitDepthShort,
                                                  kOfxBitDepthHalf, kOfxBitDepthFloat}))
        << d.label;
    ASSERT_FALSE(d.clips.empty()) << d.label;
    EXPECT_EQ(d.clips.back().name, kOfxImageEffectOutputClipName) << d.label;
    EXPECT_EQ(d.clips.back().components, std::vector<std::string>{kOfxImageComponentRGBA});
  }
}

TEST(OpenFxDoc, InputTablesListEveryClipAsDeclared) {
  const std::string doc = read_doc();
  for (const PluginDeclaration& d : declarations()) {
    std::vector<std::vector<std::string>> rows;
    for (const DeclaredClip& c : d.clips) rows.push_back(clip_row(c));
    expect_rows(d.label + " inputs", rows, section(doc, d.label).clips, kClipHeader);
  }
}

TEST(OpenFxDoc, ParameterTablesListEveryParameterAsDeclared) {
  const std::string doc = read_doc();
  for (const PluginDeclaration& d : declarations()) {
    std::vector<std::vector<std::string>> rows;
    for (const DeclaredParam& p : d.params) {
      rows.push_back(param_row(p));
      for (const std::string& cell : rows.back())
        EXPECT_EQ(cell.find('|'), std::string::npos) << d.label << ": a cell holds '|': " << cell;
    }
    expect_rows(d.label + " parameters", rows, section(doc, d.label).params, kParamHeader);
  }
}

// A changed default in the document is caught (the check above, on an edited copy).
TEST(OpenFxDoc, AChangedDefaultIsCaught) {
  const std::vector<PluginDeclaration> all = declarations();
  ASSERT_FALSE(all.empty());
  const PluginDeclaration& d = all.front();
  ASSERT_FALSE(d.params.empty());
  std::vector<std::vector<std::string>> rows, edited;
  for (const DeclaredParam& p : d.params) rows.push_back(param_row(p));
  edited = rows;
  edited[0][3] += "0";
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
    expect_rows("edited", rows, edited, kParamHeader);
  }
  ASSERT_EQ(failures.size(), 1);
  EXPECT_NE(std::string(failures.GetTestPartResult(0).message()).find("default"),
            std::string::npos);
}

TEST(OpenFxDoc, PrintsTheTablesOnRequest) {
  const char* print = std::getenv("CREASE_PRINT_OPENFX_TABLES");
  if (!print || !*print) GTEST_SKIP() << "CREASE_PRINT_OPENFX_TABLES is not set";
  for (const PluginDeclaration& d : declarations()) {
    std::cout << "### " << d.label << "\n\n`" << d.identifier << "`, version " << version(d)
              << "\n\n> " << d.description << "\n\n"
              << table_line(kClipHeader) << "\n|---|---|---|---|---|\n";
    for (const DeclaredClip& c : d.clips) std::cout << table_line(clip_row(c)) << "\n";
    std::cout << "\n" << table_line(kParamHeader) << "\n|---|---|---|---|---|---|---|\n";
    for (const DeclaredParam& p : d.params) std::cout << table_line(param_row(p)) << "\n";
    std::cout << "\n";
  }
}

}  // namespace
}  // namespace crease
