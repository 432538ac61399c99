// The user guide's plugin example: a thermostat (the classic hybrid system
// of the HyEQ literature) compiled into a shared library against the
// installed libhybrid, then run by `hybridsim --plugin libthermostat_plugin.so`.
//
// State (z, q): temperature z, heater q ∈ {0, 1}.
//   flow   z' = −z + z_out + heat·q,  q' = 0
//   C = {q = 0, z ≥ z_min} ∪ {q = 1, z ≤ z_max},  D = {q = 0, z ≤ z_min} ∪ {q = 1, z ≥ z_max}
//   jump   q⁺ = 1 − q
// q only takes 0 and 1 and does not flow, so "q = 0" is written q ≤ ½: its
// atom never changes truth during flow and is never a guard that fires.
#include "hybrid/models/plugin.hpp"

using namespace hybrid;

struct Thermostat {
  static constexpr int dim = 2;
  enum { z, q };
  static constexpr std::array<std::string_view, dim> components{"z", "q"};
  double z_out = 10.0, heat = 20.0, z_min = 18.0, z_max = 22.0;

  Vec<2> flow(const Vec<2>& x) const { return {-x[z] + z_out + heat * x[q], 0.0}; }
  Vec<2> jump(const Vec<2>& x) const { return {x[z], 1.0 - x[q]}; }
  // at_least<dim>(z, ...): the index is checked against dim when the plugin
  // compiles (at_least<dim>(2, ...) would not compile).
  Set<2> flow_set() const {
    return (at_most<dim>(q, 0.5) && at_least<dim>(z, z_min)) || (at_least<dim>(q, 0.5) && at_most<dim>(z, z_max));
  }
  Set<2> jump_set() const {
    return (at_most<dim>(q, 0.5) && at_most<dim>(z, z_min)) || (at_least<dim>(q, 0.5) && at_least<dim>(z, z_max));
  }
  void validate() const {
    if (!(z_min < z_max)) throw InvalidArgument("z_min must be < z_max");
  }
};

// Squared distance of z to the band [z_min, z_max]: it cannot increase while
// flowing if the heater can lift z above z_min (z_out + heat > z_min) and the
// outside pulls it below z_max (z_out < z_max); jumps leave it unchanged.
struct BandDistance {
  static constexpr int dim = 2;
  double z_min = 18.0, z_max = 22.0;
  double value(const Vec<2>& x) const {
    const double below = std::max(0.0, z_min - x[0]), above = std::max(0.0, x[0] - z_max);
    return below * below + above * above;
  }
  Vec<2> gradient(const Vec<2>& x) const {
    return {-2.0 * std::max(0.0, z_min - x[0]) + 2.0 * std::max(0.0, x[0] - z_max), 0.0};
  }
};

HYBRID_PLUGIN(registrar) {
  registrar
      .add_model<Thermostat>("thermostat", "heater with hysteresis: z' = -z + z_out + heat q, q toggles at z_min/z_max",
                             {{"z_out", &Thermostat::z_out, "outside temperature"},
                              {"heat", &Thermostat::heat, "heater power (temperature rise when on)"},
                              {"z_min", &Thermostat::z_min, "switch the heater on below this"},
                              {"z_max", &Thermostat::z_max, "switch the heater off above this"}},
                             {20.0, 1.0})
      .with_description(
          "flow: z' = -z + z_out + heat q, q' = 0 on C = {q = 0, z >= z_min} u {q = 1, z <= z_max}\n"
          "jump: q+ = 1 - q on D = {q = 0, z <= z_min} u {q = 1, z >= z_max}\n");
  // `hybridsim check` samples z in [0, 40] and q in {0, 1}; the band is the
  // model's own (its parameters as set on the command line).
  registrar.add_certificate<Thermostat>(
      "band-distance", {"thermostat"},
      {.lo = {0.0, 0.0}, .hi = {40.0, 1.0}, .discrete = {{.component = Thermostat::q, .values = {0.0, 1.0}}}},
      [](const Thermostat& m) {
        return BandDistance{m.z_min, m.z_max};
      });
}
