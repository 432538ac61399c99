#include "hybridsim/describe_command.hpp"

#include "hybrid/models/registry.hpp"

namespace hybridsim {

int describe_model(const std::string& name, std::ostream& out) {
  auto m = hybrid::models::make_model(name);  // an alias describes the model under its catalogue name
  out << m->name() << ": " << m->summary() << "\n";
  if (const std::string words = hybrid::models::model_description(name); !words.empty()) out << "\n" << words;
  const std::vector<std::string> names = m->component_names();
  out << "\nstate components (in --x0 order):\n";
  for (const auto& c : names) out << "  " << c << "\n";
  out << "\nparameters (defaults; --param NAME=VALUE):\n";
  for (const auto& p : m->parameters()) out << "  " << p.name << " = " << p.text() << "  " << p.description << "\n";
  if (m->parameters().empty()) out << "  (none)\n";
  out << "\ndefault x0:";
  for (double v : m->default_initial_state()) out << " " << hybrid::number_text(v);
  out << "\n\nas evaluated (atoms g(x) >= 0; every atom is also an event function):\n";
  if (const auto r = m->relay()) {
    out << "relay inclusion x' in f(x) - B F Sign(c'x), F = " << hybrid::number_text(r->F)
        << " (time-stepped: --solver moreau)\n";
    out << "C = " << r->flow_set.describe(names) << "\nD = " << r->jump_set.describe(names) << "\n";
  } else {
    const auto e = m->erased();
    out << "C = " << e.flow_set.describe(names) << "\nD = " << e.jump_set.describe(names) << "\n";
  }
  if (m->default_priority()) out << "priority on C and D: the model's own rule (--priority model)\n";
  if (const auto pa = m->piecewise_affine()) {
    out << "piecewise-affine data: " << pa->flows.size() << " flow pieces, " << pa->jumps.size()
        << " jump pieces (check --prove)" << (pa->search ? "; a certificate search (certify)" : "") << "\n";
  }
  return 0;
}

}  // namespace hybridsim
