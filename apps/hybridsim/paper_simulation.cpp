#include "hybridsim/paper_simulation.hpp"

#include "hybridsim/paper_format.hpp"

namespace hybridsim::paper {

std::string Settings::moreau() const { return "Moreau prox, h = " + fmt(h); }

Settings settings_for(bool quick) {
  Settings s;
  s.quick = quick;
  if (quick) {
    s.h = 1e-3;
    s.every = 10;
    s.T = 30.0;
    s.check_samples = 10000;
    s.T_rep = 10.0;
    s.rep_steps = {1e-3};
  }
  return s;
}

hybrid::SimulationOptions automaton_options() {
  return {.priority = hybrid::Priority::model, .rtol = 1e-10, .atol = 1e-12, .max_step = 1e-2};
}

}  // namespace hybridsim::paper
