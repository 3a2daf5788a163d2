// rigflow help [COMMAND] [--markdown]: one command's help, or docs/cli.md generated from the
// parser itself, so the reference cannot drift from the options (tests/cli/docs_test.cc).
#include <algorithm>
#include <iostream>
#include <set>
#include <sstream>
#include <vector>

#include "framework/cli/commands.h"
#include "framework/error.h"

namespace rigflow::cli {

namespace {

// A table cell: '|' would end the cell, a newline the row.
std::string cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string names_of(const std::vector<const CLI::Option*>& options) {
  std::string text;
  for (const CLI::Option* o : options) text += (text.empty() ? "" : ", ") + std::string("`") + o->get_name() + "`";
  return text;
}

// What an option takes: "flag", or its value type with the validators' words (FLOAT:POSITIVE).
std::string takes(const CLI::Option& option) {
  if (option.get_items_expected_max() == 0) return "flag";
  std::string type = option.get_type_name();
  if (option.get_items_expected_max() > 1) type += " (repeatable)";
  return type;
}

// "required", "default 0.5", "needs `--turn-radius`", "excludes `--fix`", joined.
std::string conditions(const CLI::Option& option) {
  std::vector<std::string> parts;
  if (option.get_required()) parts.push_back("required");
  if (!option.get_default_str().empty()) parts.push_back("default " + option.get_default_str());
  const auto sorted = [](const std::set<CLI::Option*>& set) {
    std::vector<const CLI::Option*> list(set.begin(), set.end());
    std::sort(list.begin(), list.end(), [](auto* a, auto* b) { return a->get_name() < b->get_name(); });
    return list;
  };
  if (!option.get_needs().empty()) parts.push_back("needs " + names_of(sorted(option.get_needs())));
  if (!option.get_excludes().empty()) parts.push_back("excludes " + names_of(sorted(option.get_excludes())));
  std::string text;
  for (const auto& p : parts) text += (text.empty() ? "" : "; ") + p;
  return text;
}

std::vector<const CLI::App*> commands_of(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App*) { return true; });
}

void command_markdown(const CLI::App& command, std::ostream& out) {
  const std::string name = command.get_name();
  std::string usage = "rigflow " + name;
  const auto options = command.get_options([&](const CLI::Option* o) { return o != command.get_help_ptr(); });
  for (const CLI::Option* o : options)
    if (o->get_positional()) usage += o->get_required() ? " " + o->get_name(true) : " [" + o->get_name(true) + "]";
  bool has_named = false;
  for (const CLI::Option* o : options) has_named = has_named || o->nonpositional();
  if (has_named) usage += " [OPTIONS]";
  out << "\n## `rigflow " << name << "`\n\n" << command.get_description() << "\n\n```\n" << usage << "\n```\n";
  for (const auto& alias : command.get_aliases()) out << "\nAlso `rigflow " << alias << "`.\n";
  if (options.empty()) return;
  out << "\n| argument | takes | when | meaning |\n|---|---|---|---|\n";
  for (const CLI::Option* o : options) {
    const std::string names = o->get_positional() ? o->get_name(true) : o->get_name(false, true);
    out << "| `" << cell(names) << "` | " << cell(takes(*o)) << " | " << cell(conditions(*o)) << " | "
        << cell(o->get_description()) << " |\n";
  }
}

}  // namespace

std::string cli_markdown(const CLI::App& app) {
  std::ostringstream out;
  out << "# Command-line reference\n\n"
      << "Generated from the command-line parser by `rigflow help --markdown`; do not edit by hand. After\n"
      << "adding or changing a command or an option, regenerate it with\n\n"
      << "```\nbuild/rigflow help --markdown > docs/cli.md\n```\n\n"
      << "(`tests/cli/docs_test.cc` fails while this file is stale.)\n\n"
      << app.get_description() << ".\n\n"
      << "Every command also takes `-h`/`--help`; `rigflow help COMMAND` prints the same.\n\n"
      << "Exit status: 0 success; 1 a problem in the files or the run (`FILE:LINE:COL: error: ...`);\n"
      << "2 a bad command line (an unknown command or option, a missing argument); 3 an internal error.\n\n"
      << "| command | what it does |\n|---|---|\n";
  for (const CLI::App* command : commands_of(app))
    out << "| [`" << command->get_name() << "`](#rigflow-" << command->get_name() << ") | "
        << cell(command->get_description()) << " |\n";
  for (const CLI::App* command : commands_of(app)) command_markdown(*command, out);
  return out.str();
}

std::string unknown_command_message(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* command : commands_of(app)) names.push_back(command->get_name());
  std::string hint = did_you_mean(word, names);
  if (hint.empty()) {
    hint = " (the commands are ";
    for (size_t i = 0; i < names.size(); ++i) hint += (i ? ", " : "") + names[i];
    hint += ")";
  }
  return "error: unknown command '" + word + "'" + hint + "\nRun with --help for more information.";
}

Action add_help_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("help", "Print the help of a command, or this reference (--markdown)");
  auto command = std::make_shared<std::string>();
  auto markdown = std::make_shared<bool>(false);
  cmd->add_option("COMMAND", *command, "the command to explain (default: the list of commands)");
  cmd->add_flag("--markdown", *markdown, "print docs/cli.md, every command and option");
  return [&app, command, markdown]() {
    if (*markdown) {
      std::cout << cli_markdown(app);
      return 0;
    }
    if (command->empty()) {  // (app.help() would explain the command parsed: help itself)
      std::cout << app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
      return 0;
    }
    for (const CLI::App* sub : commands_of(app))
      if (sub->check_name(*command)) {  // its name or an alias (linearise)
        std::cout << sub->help(app.get_name());  // as `rigflow COMMAND --help` prints it
        return 0;
      }
    std::cerr << unknown_command_message(app, *command) << "\n";
    return 2;
  };
}

}  // namespace rigflow::cli
