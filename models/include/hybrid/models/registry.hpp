#pragma once
// The model catalogue by name, for the program boundary (hybridsim, the
// paper reproduction). Hot loops use the model structs directly.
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
};

std::vector<CatalogueEntry> catalogue();
// A fresh instance with default parameters; throws InvalidArgument naming the
// unknown model and listing the known ones.
std::unique_ptr<RunnableModel> make_model(std::string_view name);

// The sets and maps in words with the paper's equation numbers (several
// lines); empty for a model without one (a plugin's).
std::string model_description(std::string_view name);

// A plugin's models join the catalogue (after the built-in ones) and its
// certificates the list below. Throws InvalidArgument, naming `origin` (the
// library's path), when a name is empty or already taken; then nothing of
// that plugin is added.
void add_plugin_entries(const plugin::Registrar& entries, const std::string& origin);
const std::vector<plugin::CertificateEntry>& plugin_certificates();

}  // namespace hybrid::models
