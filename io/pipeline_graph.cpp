// SPDX-License-Identifier: Apache-2.0
#include "io/pipeline_graph.h"

#include <cctype>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/json_file.h"
#include "io/message_value.h"
#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

bool valid_step_name(const std::string& name) {
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return !name.empty();
}

std::vector<std::string> op_words(const JsonValue& value) {
  std::vector<std::string> words;
  const std::string text = value.string("an operation such as \"diff\" (a string)");
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t space = text.find(' ', start);
    if (space == std::string::npos) space = text.size();
    if (space > start) words.push_back(text.substr(start, space - start));
    start = space + 1;
  }
  if (words.empty()) value.fail("expected an operation such as \"diff\", got only spaces");
  return words;
}

/// A file argument: a path or a non-empty array of paths.
StepArgument file_argument(const JsonValue& value, const std::string& key) {
  StepArgument argument{key, {}, false, value.where()};
  if (value.json().is_array()) {
    for (const JsonValue& element : value.array(1))
      argument.values.push_back(element.string("a file name (a string)"));
  } else {
    argument.values.push_back(value.string("a file name (a string) or an array of them"));
  }
  return argument;
}

/// How a JSON number reads on a command line: integers as integers, others in their shortest
/// round-trip form, so the subcommand parses back the very number the graph holds.
std::string number_text(const JsonValue& value) {
  const nlohmann::json& j = value.json();
  if (j.is_number_integer())
    return j.is_number_unsigned() ? std::to_string(j.get<std::uint64_t>())
                                  : std::to_string(j.get<std::int64_t>());
  return fmt::format("{}", value.number());
}

std::string scalar_text(const JsonValue& value) {
  if (value.json().is_number()) return number_text(value);
  return value.string("a string or a number");
}

/// A parameter: a string, a number, true/false (a flag) or an array of strings and numbers.
/// Returns false for a flag that is off (the option is left out).
bool parameter(const JsonValue& value, const std::string& key, StepArgument& out) {
  out = {key, {}, false, value.where()};
  const nlohmann::json& j = value.json();
  if (j.is_boolean()) {
    out.flag = true;
    return j.get<bool>();
  }
  if (j.is_array()) {
    for (const JsonValue& element : value.array(1)) out.values.push_back(scalar_text(element));
  } else {
    out.values.push_back(scalar_text(value));
  }
  return true;
}

/// An object with any keys: they name the subcommand's arguments, checked against it later.
void require_any_object(const JsonValue& value) {
  if (!value.json().is_object())
    value.fail(fmt::format("expected an object of argument names and values, got {}",
                           value.json().is_array() ? "an array" : value.json().dump()));
}

std::vector<StepArgument> file_arguments(const JsonValue& step, const char* member) {
  std::vector<StepArgument> arguments;
  if (!step.has(member)) return arguments;
  const JsonValue object = step[member];
  require_any_object(object);
  for (const auto& [key, _] : object.json().items())
    arguments.push_back(file_argument(object[key], key));
  return arguments;
}

}  // namespace

std::string PipelineStep::label() const {
  std::string words;
  for (const std::string& w : op) words += (words.empty() ? "" : " ") + w;
  return fmt::format("{} ({})", name, words);
}

fs::path PipelineGraph::resolve(const std::string& pattern) const {
  fs::path p(pattern);
  return (p.is_absolute() ? p : folder / p).lexically_normal();
}

PipelineGraph read_pipeline_graph(const fs::path& file) {
  const nlohmann::json document = read_json_file(file);
  const JsonValue root(file, document, "");
  root.require_object({"steps"});

  PipelineGraph graph;
  graph.file = file;
  graph.folder = fs::absolute(file).parent_path();
  std::set<std::string> names;
  for (const JsonValue& at : root["steps"].array(1)) {
    at.require_object({"name", "op", "inputs", "outputs", "params"});
    PipelineStep step;
    step.where = at.where();
    step.name = at["name"].string("a step name (a string)");
    if (!valid_step_name(step.name))
      at["name"].fail(fmt::format("{} is not a step name: use letters, digits, _, - and .",
                                  quote_for_message(step.name)));
    if (!names.insert(step.name).second)
      at["name"].fail(fmt::format("two steps are named {}; step names must be unique",
                                  quote_for_message(step.name)));
    step.op = op_words(at["op"]);
    step.inputs = file_arguments(at, "inputs");
    step.outputs = file_arguments(at, "outputs");
    if (step.outputs.empty())
      at.fail(
          "the step has no outputs; give \"outputs\": {\"output\": \"PATH\"} (a step that "
          "writes nothing would run on every resume)");
    if (at.has("params")) {
      const JsonValue params = at["params"];
      require_any_object(params);
      for (const auto& [key, _] : params.json().items()) {
        StepArgument argument;
        if (parameter(params[key], key, argument)) step.parameters.push_back(std::move(argument));
      }
    }
    graph.steps.push_back(std::move(step));
  }
  return graph;
}

}  // namespace crease
