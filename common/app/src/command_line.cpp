#include "vantage/app/command_line.hpp"

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "vantage/app/logging.hpp"

namespace vantage::app {
namespace {

/// The command that was being parsed when the error came: the deepest subcommand given.
const CLI::App* innermost(const CLI::App& app) {
  const CLI::App* current = &app;
  for (;;) {
    const std::vector<const CLI::App*> parsed = current->get_subcommands({});
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : parsed)
      if (sub->parsed()) next = sub;
    if (next == nullptr) return current;
    current = next;
  }
}

std::string command_path(const CLI::App& app, const CLI::App& command, const std::string& program) {
  std::string path = program;
  if (&command != &app) path += " " + command.get_name();
  return path;
}

std::string subcommand_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({}))
    names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

/// The message of a parse error, naming what is at fault. CLI11 checks required options
/// before unexpected arguments, so "sim --frob" would otherwise say "--scenario is
/// required": an unknown flag or command is reported first.
std::string describe(const CLI::App& app, const CLI::App& command, const CLI::ParseError& error) {
  const std::vector<std::string> extras = command.remaining();
  const bool wants_command = &command == &app && !app.get_subcommands({}).empty();
  if (!extras.empty()) {
    const std::string& first = extras.front();
    if (first.size() > 1 && first[0] == '-') return "unknown flag '" + first + "'";
    if (wants_command)
      return "unknown command '" + first + "' (commands: " + subcommand_names(app) + ")";
    return "unexpected argument '" + first + "'";
  }
  if (wants_command && app.get_require_subcommand_min() > 0 && app.get_subcommands().empty())
    return "a command is required (commands: " + subcommand_names(app) + ")";
  return error.what();
}

}  // namespace

std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  const std::string program =
      argc > 0 ? std::filesystem::path(argv[0]).filename().string() : std::string("vantage");
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::Success& done) {  // --help, --version
    return app.exit(done) == 0 ? exit_code::ok : exit_code::bad_input;
  } catch (const CLI::ParseError& error) {
    const CLI::App& command = *innermost(app);
    const std::string path = command_path(app, command, program);
    std::cerr << path << ": " << describe(app, command, error) << "\n"
              << "Run '" << path << " --help' for the usage.\n";
    return exit_code::bad_input;
  }
}

std::string describe_exit_code(int code) {
  switch (code) {
    case exit_code::ok:
      return "ok";
    case exit_code::failed:
      return "the run failed";
    case exit_code::bad_input:
      return "bad input";
    case exit_code::strict_loss:
      return "a process of the run was lost (--strict)";
    case exit_code::world_lost:
      return "the world was lost";
    case exit_code::output_error:
      return "the output could not be written";
    case exit_code::run_conflict:
      return "another process of the same run id and name is on the domain";
    case exit_code::no_world:
      return "no world of the run appeared";
    case exit_code::interrupted:
      return "interrupted";
    default:
      return "exit code " + std::to_string(code);
  }
}

CLI::Option* add_log_level_option(CLI::App& app, LogLevel& level) {
  return app
      .add_option_function<std::string>(
          "--log-level", [&level](const std::string& name) { level = *parse_log_level(name); },
          "Log messages from this level up, on stderr: trace | debug | info | warn | error | off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->default_str(to_string(level));
}

}  // namespace vantage::app
