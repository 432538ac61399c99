#include "hybridsim/command_table.hpp"

#include <algorithm>
#include <memory>

#include "hybrid/errors.hpp"
#include "hybrid/models/registry.hpp"
#include "hybridsim/arc_command.hpp"
#include "hybridsim/certify_command.hpp"
#include "hybridsim/check_command.hpp"
#include "hybridsim/compare_command.hpp"
#include "hybridsim/describe_command.hpp"
#include "hybridsim/paper_command.hpp"
#include "hybridsim/plot_command.hpp"
#include "hybridsim/run_config.hpp"
#include "hybridsim/run_options.hpp"
#include "hybridsim/run_setup.hpp"
#include "hybridsim/run_single.hpp"

namespace hybridsim {

namespace {

void list_models(std::ostream& out) {
  for (const auto& e : hybrid::models::catalogue()) {
    auto m = hybrid::models::make_model(e.name);
    out << e.name;
    for (std::size_t i = 0; i < e.aliases.size(); ++i) out << (i ? ", " : " (alias: ") << e.aliases[i];
    out << (e.aliases.empty() ? "" : ")") << "\n    " << e.summary << "\n    state: ";
    const auto names = m->component_names();
    for (std::size_t i = 0; i < names.size(); ++i) out << (i ? ", " : "") << names[i];
    out << "\n";
    for (const auto& p : m->parameters())
      out << "    --param " << p.name << "=" << p.text() << "  " << p.description << "\n";
  }
}

Command add_list(CLI::App& program, const CommandContext& c) {
  auto* list = program.add_subcommand("list", "list the models with their state components and parameters");
  return {list, [&c] {
            list_models(c.out);
            return 0;
          }};
}

Command add_describe(CLI::App& program, const CommandContext& c) {
  auto name = std::make_shared<std::string>();
  auto* describe = program.add_subcommand("describe", "a model's components, parameters, sets and maps");
  describe->add_option("model", *name, "model name")->required();
  return {describe, [name, &c] { return describe_model(*name, c.out); }};
}

Command add_run(CLI::App& program, const CommandContext& c) {
  auto a = std::make_shared<RunArguments>();
  auto* run = program.add_subcommand("run", "simulate one model, from one or several initial states");
  add_run_options(*run, *a);
  return {run, [a, run, &c] {
            if (a->config.empty()) {
              // (An empty MODEL is given, and then an unknown model.)
              if (run->get_option("model")->count() == 0) {
                throw hybrid::InvalidArgument("run needs a model: hybridsim run MODEL [options] (or --config FILE)");
              }
              validate_simulator_options(*a);
              return run_model(*a, c.out, c.err);
            }
            // The file's run, then the command line's options on top of it.
            const auto run_word = std::find(c.args.begin(), c.args.end(), "run");
            const RunArguments merged =
                merge_command_line(load_run_config(a->config, a->max_input_bytes), {run_word + 1, c.args.end()});
            validate_simulator_options(merged);
            return run_model(merged, c.out, c.err);
          }};
}

// A command whose arguments struct is bound by its own add_X_command.
template <class Arguments, CLI::App* (*add)(CLI::App&, Arguments&), int (*run)(const Arguments&, std::ostream&)>
Command add_simple(CLI::App& program, const CommandContext& c) {
  auto a = std::make_shared<Arguments>();
  return {add(program, *a), [a, &c] { return run(*a, c.out); }};
}

Command add_arc(CLI::App& program, const CommandContext& c) {
  auto a = std::make_shared<ArcArguments>();
  const ArcCommands commands = add_arc_commands(program, *a);
  // (Unparsed arc commands are refused before parsing: arc_word_problem.)
  return {program.get_subcommand("arc"), [a, commands, &c] { return run_arc_command(commands, *a, c.out) ? 0 : 2; }};
}

constexpr CommandSpec kCommands[] = {
    {"list", &add_list},
    {"describe", &add_describe},
    {"run", &add_run},
    {"check", &add_simple<CheckArguments, &add_check_command, &run_check>},
    {"certify", &add_simple<CertifyArguments, &add_certify_command, &run_certify>},
    {"compare", &add_simple<CompareArguments, &add_compare_command, &run_compare>},
    {"plot", &add_simple<PlotArguments, &add_plot_command, &run_plot>},
    {"paper", &add_simple<PaperArguments, &add_paper_command, &run_paper>},
    {"arc", &add_arc},
};

}  // namespace

std::span<const CommandSpec> command_table() { return kCommands; }

std::string command_names() {
  std::string names;
  for (const auto& c : kCommands) names += (names.empty() ? "" : ", ") + std::string(c.name);
  return names;
}

bool is_command(std::string_view word) {
  return std::any_of(std::begin(kCommands), std::end(kCommands), [&](const CommandSpec& c) { return c.name == word; });
}

}  // namespace hybridsim
