#include "hybridsim/plugin_loader.hpp"

#include <dlfcn.h>

#include "hybrid/errors.hpp"
#include "hybrid/model_error.hpp"
#include "hybrid/models/registry.hpp"

namespace hybridsim {

namespace {

void load_one(const std::string& path) {
  // RTLD_LOCAL: two plugins may both carry (their own copy of) libhybrid.
  // The handle is never closed: the registered factories live in it.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw hybrid::InvalidArgument("--plugin " + path + ": cannot load (" + (why ? why : "unknown reason") + ")");
  }
  using AbiFn = int (*)();
  using RegisterFn = void (*)(hybrid::plugin::Registrar&);
  auto abi = reinterpret_cast<AbiFn>(dlsym(handle, "hybrid_plugin_abi_version"));
  auto reg = reinterpret_cast<RegisterFn>(dlsym(handle, "hybrid_plugin_register"));
  if (!abi || !reg) {
    throw hybrid::InvalidArgument("--plugin " + path +
                                  ": not a libhybrid plugin (no hybrid_plugin_register; use HYBRID_PLUGIN or "
                                  "HYBRID_REGISTER_MODEL from hybrid/models/plugin.hpp)");
  }
  if (abi() != hybrid::plugin::kPluginAbiVersion) {
    throw hybrid::InvalidArgument("--plugin " + path + ": built for plugin ABI " + std::to_string(abi()) +
                                  ", this hybridsim has ABI " + std::to_string(hybrid::plugin::kPluginAbiVersion) +
                                  " (rebuild it against this installation)");
  }
  hybrid::plugin::Registrar r;
  try {
    reg(r);
  } catch (...) {
    throw hybrid::InvalidArgument("--plugin " + path + ": registration failed: " + hybrid::current_exception_message());
  }
  if (r.models.empty() && r.certificates.empty()) {
    throw hybrid::InvalidArgument("--plugin " + path + ": registers no model");
  }
  // A plugin may not shadow the built-in certificates of `hybridsim check`.
  for (const auto& c : r.certificates) {
    if (hybrid::models::is_builtin_certificate(c.name)) {
      throw hybrid::InvalidArgument("--plugin " + path + ": certificate name '" + c.name + "' is built in");
    }
  }
  hybrid::models::add_plugin_entries(r, path);
}

}  // namespace

void load_plugins(std::vector<std::string>& args) {
  std::vector<std::string> rest, paths;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--plugin") {
      if (i + 1 == args.size() || args[i + 1].empty() || args[i + 1].rfind("--", 0) == 0) {
        throw hybrid::InvalidArgument("--plugin needs the path of a shared library");
      }
      paths.push_back(args[++i]);
    } else if (args[i].rfind("--plugin=", 0) == 0) {
      paths.push_back(args[i].substr(9));
      if (paths.back().empty()) throw hybrid::InvalidArgument("--plugin needs the path of a shared library");
    } else {
      rest.push_back(args[i]);
    }
  }
  for (const auto& p : paths) load_one(p);
  args = std::move(rest);
}

}  // namespace hybridsim
