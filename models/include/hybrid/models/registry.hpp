#pragma once
// The model catalogue by name, for the program boundary (hybridsim, the
// paper reproduction). Hot loops use the model structs directly.
//
// Built-in models and certificates register through plugin::Registrar like
// a plugin's (models/src/builtin_models.hpp lists the files that do).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hybrid/models/plugin.hpp"
#include "hybrid/runnable_model.hpp"

namespace hybrid::models {

struct CatalogueEntry {
  std::string name;
  std::string summary;
  std::vector<std::string> aliases{};  // older names it also answers to
};

std::vector<CatalogueEntry> catalogue();
// A fresh instance with default parameters, by its name or an alias (the
// instance carries the canonical name); throws InvalidArgument naming the
// unknown model and listing the known ones.
std::unique_ptr<RunnableModel> make_model(std::string_view name);
// The catalogue's name for a name or alias; an unknown name unchanged.
std::string canonical_model_name(std::string_view name);

// The sets and maps in words with the paper's equation numbers (several
// lines); empty for a model without one.
std::string model_description(std::string_view name);

// A plugin's models join the catalogue (after the built-in ones) and its
// certificates the list below. Throws InvalidArgument, naming `origin` (the
// library's path), when a name is empty or already taken (by a model, an
// alias or a certificate); then nothing of that plugin is added.
void add_plugin_entries(const plugin::Registrar& entries, const std::string& origin);

// Every certificate `hybridsim check` knows: the built-in ones (the paper's
// V25, Vbar27, Vhat35, Vinf37, Ve47), then the plugins'.
const std::vector<plugin::CertificateEntry>& certificates();
const plugin::CertificateEntry* find_certificate(std::string_view name);
bool is_builtin_certificate(std::string_view name);

}  // namespace hybrid::models
