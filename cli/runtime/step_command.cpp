// SPDX-License-Identifier: Apache-2.0
#include "cli/runtime/step_command.h"

#include <algorithm>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/runtime/operations.h"
#include "nodes/error.h"

namespace crease {

namespace {

std::vector<CLI::App*> subcommands_of(CLI::App* app) {
  std::vector<CLI::App*> subs;
  for (CLI::App* sub : app->get_subcommands([](CLI::App* s) { return !s->get_name().empty(); }))
    subs.push_back(sub);
  return subs;
}

std::string names_of(const std::vector<CLI::App*>& subs) {
  std::vector<std::string> names;
  for (CLI::App* s : subs) names.push_back(s->get_name());
  return fmt::format("{}", fmt::join(names, ", "));
}

std::string op_text(const PipelineStep& step) {
  return fmt::format("{}", fmt::join(step.op, " "));
}

CLI::App* find_operation(CLI::App& app, const PipelineGraph& graph, const PipelineStep& step) {
  CLI::App* at = &app;
  for (std::size_t w = 0; w < step.op.size(); ++w) {
    std::vector<CLI::App*> subs = subcommands_of(at);
    auto it = std::find_if(subs.begin(), subs.end(),
                           [&](CLI::App* s) { return s->get_name() == step.op[w]; });
    if (it == subs.end())
      throw_bad_input(fmt::format("{}: {}.op: '{}' is not a Crease operation{}; they are: {}",
                                  graph.file.string(), step.where, op_text(step),
                                  w == 0 && (step.op[0] == "run" || step.op[0] == "farm")
                                      ? " a step can run (graphs do not nest)"
                                      : "",
                                  names_of(subs)));
    at = *it;
  }
  if (std::vector<CLI::App*> subs = subcommands_of(at); !subs.empty())
    throw_bad_input(fmt::format("{}: {}.op: '{}' needs one of its own subcommands: {}",
                                graph.file.string(), step.where, op_text(step), names_of(subs)));
  return at;
}

std::string option_name(const CLI::Option* option) {
  if (option->get_positional()) return option->get_name(true);
  if (!option->get_lnames().empty()) return "--" + option->get_lnames().front();
  return "-" + option->get_snames().front();
}

std::string argument_names(CLI::App* op) {
  std::vector<std::string> names;
  for (const CLI::Option* option : op->get_options())
    if (option->get_positional() || option->nonpositional()) {
      const std::string name = option_name(option);
      if (name != "--help") names.push_back(name);
    }
  return fmt::format("{}", fmt::join(names, ", "));
}

/// The option `key` names: a positional by its name, an option by its long name with or without
/// dashes, or by `-x`.
CLI::Option* find_argument(CLI::App* op, const std::string& key) {
  if (!key.empty() && key[0] == '-') {
    CLI::Option* option = op->get_option_no_throw(key);
    return option && !option->get_positional() ? option : nullptr;
  }
  for (CLI::Option* option : op->get_options())
    if (option->get_positional() && option->get_name(true) == key) return option;
  return op->get_option_no_throw("--" + key);
}

bool is_flag(const CLI::Option* option) {
  return option->get_expected_max() == 0;
}

}  // namespace

StepCommands::StepCommands(const PipelineGraph& graph) : graph_(graph) {
  Operations operations;
  for (const PipelineStep& step : graph.steps) {
    CLI::App* op = find_operation(operations.app(), graph, step);
    std::vector<const CLI::Option*> positionals;
    for (const CLI::Option* option : op->get_options())
      if (option->get_positional()) positionals.push_back(option);

    std::vector<Binding>& bindings = bindings_.emplace_back();
    std::vector<std::pair<const CLI::Option*, std::string>> bound;  // option, where
    auto bind = [&](const StepArgument& argument, Binding::From from, std::size_t index) {
      auto fail = [&](const std::string& problem) {
        throw_bad_input(fmt::format("{}: {}: {}", graph.file.string(), argument.where, problem));
      };
      CLI::Option* option = find_argument(op, argument.key);
      if (!option || option_name(option) == "--help")
        fail(fmt::format("'{}' has no argument '{}'; it has {}", op_text(step), argument.key,
                         argument_names(op)));
      if (option_name(option) == "--frames")
        fail(
            "a step cannot set its own frames: `crease run --frames` gives every step its frame "
            "(put frame tokens in the paths)");
      for (const auto& [other, where] : bound)
        if (other == option)
          fail(fmt::format("names the same argument ({}) as {}", option_name(option), where));
      bound.emplace_back(option, argument.where);
      if (from != Binding::From::Parameters && is_flag(option))
        fail(fmt::format("{} is a flag, not a file: put it in \"params\" as true",
                         option_name(option)));
      if (from == Binding::From::Parameters && argument.flag && !is_flag(option))
        fail(fmt::format("{} takes a value, not true or false", option_name(option)));
      if (from == Binding::From::Parameters && !argument.flag && is_flag(option))
        fail(fmt::format("{} is a flag: give it true or false", option_name(option)));
      const bool positional = option->get_positional();
      const std::size_t position = std::size_t(
          std::find(positionals.begin(), positionals.end(), option) - positionals.begin());
      bindings.push_back({from, index, option_name(option), positional, position});
    };
    for (std::size_t i = 0; i < step.inputs.size(); ++i)
      bind(step.inputs[i], Binding::From::Inputs, i);
    for (std::size_t i = 0; i < step.outputs.size(); ++i)
      bind(step.outputs[i], Binding::From::Outputs, i);
    for (std::size_t i = 0; i < step.parameters.size(); ++i)
      bind(step.parameters[i], Binding::From::Parameters, i);
    std::stable_sort(bindings.begin(), bindings.end(), [](const Binding& a, const Binding& b) {
      return a.positional != b.positional ? !a.positional : a.position < b.position;
    });
  }
}

std::vector<std::string> StepCommands::arguments(std::size_t s, const StepFiles& files) const {
  const PipelineStep& step = graph_.steps[s];
  std::vector<std::string> args = step.op;
  bool separated = false;
  for (const Binding& b : bindings_[s]) {
    std::vector<std::string> values;
    bool flag = false;
    switch (b.from) {
      case Binding::From::Inputs:
        for (const auto& path : files.inputs[b.index]) values.push_back(path.string());
        break;
      case Binding::From::Outputs:
        for (const auto& path : files.outputs[b.index]) values.push_back(path.string());
        break;
      case Binding::From::Parameters:
        values = step.parameters[b.index].values;
        flag = step.parameters[b.index].flag;
        break;
    }
    if (b.positional) {
      if (!separated) args.push_back("--");
      separated = true;
      args.insert(args.end(), values.begin(), values.end());
    } else if (flag) {
      args.push_back(b.name);
    } else {
      // A short-only option cannot take `=`; its values follow it.
      const bool long_name = b.name.rfind("--", 0) == 0;
      for (const std::string& v : values) {
        if (long_name) {
          args.push_back(b.name + "=" + v);
        } else {
          args.push_back(b.name);
          args.push_back(v);
        }
      }
    }
  }
  return args;
}

void StepCommands::check(std::size_t s, const StepFiles& files) const {
  const std::vector<std::string> args = arguments(s, files);
  try {
    Operations().check(args);
  } catch (const CLI::ParseError& e) {
    throw_bad_input(fmt::format("{}: {}: step {}: {} (the step's command: {})",
                                graph_.file.string(), graph_.steps[s].where,
                                graph_.steps[s].label(), e.what(), operation_line(args)));
  }
}

void StepCommands::run(std::size_t s, const StepFiles& files) const {
  try {
    Operations().run(arguments(s, files), true);
  } catch (const CLI::ParseError& e) {
    throw_bad_input(
        fmt::format("{}: step {}: {}", graph_.file.string(), graph_.steps[s].label(), e.what()));
  }
}

}  // namespace crease
