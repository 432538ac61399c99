#pragma once
// The model catalogue by name, for the program boundary (hybridsim, the
// paper reproduction). Hot loops use the model structs directly.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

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

}  // namespace hybrid::models
