#pragma once
// The built-in models and certificates register exactly as a plugin does
// (plugin::Registrar), one function per file of related models. The list
// is explicit, not self-registration by static objects: an object file of a
// static library that nothing references is dropped by the linker, and its
// models would silently vanish.
#include "hybrid/models/plugin.hpp"

namespace hybrid::models::builtin {

void register_elementary_models(plugin::Registrar& r);   // elementary_models.cpp
void register_friction_loops(plugin::Registrar& r);      // friction_loop_models.cpp
void register_automata(plugin::Registrar& r);            // automaton_models.cpp
void register_fireflies(plugin::Registrar& r);           // fireflies_model.cpp
void register_paper_certificates(plugin::Registrar& r);  // paper_certificate_entries.cpp

// All of the above, in catalogue order (`hybridsim list`).
inline void register_all(plugin::Registrar& r) {
  register_elementary_models(r);
  register_friction_loops(r);
  register_automata(r);
  register_fireflies(r);
  register_paper_certificates(r);
}

}  // namespace hybrid::models::builtin
