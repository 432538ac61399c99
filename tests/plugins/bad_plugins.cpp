// Libraries the loader must refuse, one per PLUGIN_KIND (a compile
// definition), each with the message a user should see.
#include <stdexcept>

#include "hybrid/models/plugin.hpp"

#if PLUGIN_KIND == 1  // not a plugin: a shared library without the entry points
extern "C" int some_function() { return 1; }
#elif PLUGIN_KIND == 2  // built against another plugin ABI
extern "C" int hybrid_plugin_abi_version() { return 999; }
extern "C" void hybrid_plugin_register(hybrid::plugin::Registrar&) {}
#elif PLUGIN_KIND == 3  // registration throws
HYBRID_PLUGIN(r) {
  (void)r;
  throw std::runtime_error("no licence server");
}
#elif PLUGIN_KIND == 4  // takes a built-in model's name
struct Dummy {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  hybrid::Vec<1> flow(const hybrid::Vec<1>&) const { return hybrid::Vec<1>{0.0}; }
  hybrid::Vec<1> jump(const hybrid::Vec<1>& x) const { return x; }
  hybrid::Set<1> flow_set() const { return hybrid::everywhere(); }
  hybrid::Set<1> jump_set() const { return hybrid::nowhere(); }
};
HYBRID_REGISTER_MODEL(Dummy, "bouncing_ball", "clash", {}, {0.0})
#elif PLUGIN_KIND == 5  // registers nothing
HYBRID_PLUGIN(r) { (void)r; }
#endif
