#include "hybrid/models/registry.hpp"

#include <algorithm>

#include "builtin_models.hpp"

namespace hybrid::models {

namespace {

// The built-in entries first, then each plugin's in load order: catalogue
// order is `hybridsim list` order. Filled with the built-ins on first use;
// plugins are added at start-up by the program's loader, read afterwards.
struct Entries {
  plugin::Registrar all;
  std::size_t builtin_certificates = 0;  // all.certificates[0, this) are built in
};
Entries& entries() {
  static Entries e = [] {
    Entries built_in;
    builtin::register_all(built_in.all);
    built_in.builtin_certificates = built_in.all.certificates.size();
    return built_in;
  }();
  return e;
}
plugin::Registrar& registrar() { return entries().all; }

bool answers_to(const plugin::ModelEntry& e, std::string_view name) {
  return name == e.name || std::find(e.aliases.begin(), e.aliases.end(), name) != e.aliases.end();
}

const plugin::ModelEntry* find_model(std::string_view name) {
  for (const auto& e : registrar().models) {
    if (answers_to(e, name)) return &e;
  }
  return nullptr;
}

// Every name a model or certificate answers to, for the clash check.
std::vector<std::string> taken_names() {
  std::vector<std::string> taken;
  for (const auto& e : registrar().models) {
    taken.push_back(e.name);
    taken.insert(taken.end(), e.aliases.begin(), e.aliases.end());
  }
  for (const auto& c : registrar().certificates) taken.push_back(c.name);
  return taken;
}

void check_certificate(const plugin::CertificateEntry& c, const std::string& origin) {
  if (!c.bind || c.dim <= 0)
    throw InvalidArgument("plugin " + origin + ": certificate '" + c.name + "' has no value function");
  if (c.models.empty()) throw InvalidArgument("plugin " + origin + ": certificate '" + c.name + "' names no model");
  if (!c.sampling && (c.domain.lo.size() != static_cast<std::size_t>(c.dim) ||
                      c.domain.hi.size() != static_cast<std::size_t>(c.dim))) {
    throw InvalidArgument("plugin " + origin + ": certificate '" + c.name + "' needs a sampling box with " +
                          std::to_string(c.dim) + " intervals");
  }
}

}  // namespace

std::vector<CatalogueEntry> catalogue() {
  std::vector<CatalogueEntry> out;
  for (const auto& e : registrar().models) out.push_back({e.name, e.summary, e.aliases});
  return out;
}

std::unique_ptr<RunnableModel> make_model(std::string_view name) {
  if (const auto* e = find_model(name)) return e->make();
  std::string known;
  for (const auto& e : registrar().models) known += (known.empty() ? "" : ", ") + e.name;
  throw InvalidArgument("unknown model '" + std::string(name) + "' (known: " + known + ")");
}

std::string canonical_model_name(std::string_view name) {
  const auto* e = find_model(name);
  return e ? e->name : std::string(name);
}

std::string model_description(std::string_view name) {
  const auto* e = find_model(name);
  return e ? e->description : std::string();
}

void add_plugin_entries(const plugin::Registrar& r, const std::string& origin) {
  std::vector<std::string> taken = taken_names();
  auto claim = [&](const std::string& name, const char* what) {
    if (name.empty()) throw InvalidArgument("plugin " + origin + ": a " + what + " has an empty name");
    if (std::find(taken.begin(), taken.end(), name) != taken.end()) {
      throw InvalidArgument("plugin " + origin + ": " + what + " name '" + name + "' is already taken");
    }
    taken.push_back(name);
  };
  for (const auto& m : r.models) {
    claim(m.name, "model");
    for (const auto& a : m.aliases) claim(a, "model");
    if (!m.make) throw InvalidArgument("plugin " + origin + ": model '" + m.name + "' has no factory");
  }
  for (const auto& c : r.certificates) {
    claim(c.name, "certificate");
    check_certificate(c, origin);
  }
  auto& all = registrar();
  all.models.insert(all.models.end(), r.models.begin(), r.models.end());
  all.certificates.insert(all.certificates.end(), r.certificates.begin(), r.certificates.end());
}

const std::vector<plugin::CertificateEntry>& certificates() { return registrar().certificates; }

bool is_builtin_certificate(std::string_view name) {
  const auto& all = registrar().certificates;
  const auto end = all.begin() + static_cast<std::ptrdiff_t>(entries().builtin_certificates);
  return std::any_of(all.begin(), end, [&](const plugin::CertificateEntry& c) { return c.name == name; });
}

const plugin::CertificateEntry* find_certificate(std::string_view name) {
  for (const auto& c : registrar().certificates) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace hybrid::models
