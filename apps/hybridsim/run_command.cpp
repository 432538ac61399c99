#include "hybridsim/run_command.hpp"

#include <CLI/CLI.hpp>

#include <vector>

#include "hybrid/errors.hpp"
#include "hybrid/model_error.hpp"
#include "hybridsim/arc_command.hpp"
#include "hybridsim/command_table.hpp"
#include "hybridsim/output_paths.hpp"
#include "hybridsim/plugin_loader.hpp"

namespace hybridsim {

namespace {

constexpr int kBadInput = 2;

// Problems CLI11 would report less clearly: no command, an unknown first
// word, an unknown arc command. Empty when the words may be parsed.
std::string first_word_problem(const std::vector<std::string>& args) {
  if (args.empty()) return "a command is required (commands: " + command_names() + "; see --help)";
  if (!is_command(args[0]) && args[0].rfind('-', 0) != 0) {
    return "unknown command '" + args[0] + "' (commands: " + command_names() + ")";
  }
  if (args[0] == "arc") return arc_word_problem(args);
  return {};
}

int parse_and_run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"hybridsim: simulate hybrid systems (flow set C, flow map F, jump set D, jump map G)", "hybridsim"};
  app.require_subcommand(1);
  // Only for --help: load_plugins has already taken every --plugin out.
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "load a model plugin LIB.so before the command (repeatable; before or after the command)");
  const CommandContext context{args, out, err};
  std::vector<Command> commands;
  for (const auto& spec : command_table()) commands.push_back(spec.add(app, context));
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help
    err << "hybridsim: error: " << e.what() << "\n";
    return kBadInput;
  }
  for (const auto& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return kBadInput;  // (require_subcommand(1): not reached)
}

}  // namespace

int hybridsim_main(const std::vector<std::string>& raw_args, std::ostream& out, std::ostream& err) {
  std::vector<std::string> args = raw_args;
  try {
    load_plugins(args);  // before parsing: the plugins' models are valid names
    if (const std::string problem = first_word_problem(args); !problem.empty()) {
      err << "hybridsim: error: " << problem << "\n";
      return kBadInput;
    }
    refuse_bad_output_words(args);  // before CLI11 takes `--out --summary` as a file name
    return parse_and_run(args, out, err);
  } catch (const hybrid::InvalidArgument& e) {
    err << "hybridsim: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "hybridsim: internal error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    // Not from a solution (the engine contains those: model_error), e.g. a
    // plugin's parameter code: one line, never std::terminate.
    err << "hybridsim: internal error: " << hybrid::current_exception_message() << "\n";
    return 1;
  }
}

}  // namespace hybridsim
