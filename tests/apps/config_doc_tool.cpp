// config_doc_tool --check|--write docs/config.md: the key table of the run
// file reference, from the option declarations (apps/hybridsim/config_doc.hpp).
// --check exits 1 and prints the current table when the file differs
// (CTest docs.config_keys_are_current); --write rewrites the file.
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

#include "hybridsim/config_doc.hpp"

int main(int argc, char** argv) {
  const std::string mode = argc == 3 ? argv[1] : "";
  if (mode != "--check" && mode != "--write") {
    std::cerr << "usage: config_doc_tool --check|--write docs/config.md\n";
    return 2;
  }
  std::ifstream in(argv[2], std::ios::binary);
  const std::string doc{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in && !in.eof()) {
    std::cerr << "config_doc_tool: cannot read " << argv[2] << "\n";
    return 2;
  }
  try {
    const std::string current = hybridsim::with_current_key_table(doc);
    if (mode == "--write") {
      std::ofstream(argv[2], std::ios::binary) << current;
      return 0;
    }
    if (current == doc) return 0;
    std::cerr << argv[2] << " is out of date: run config_doc_tool --write " << argv[2] << "; the key table is now:\n"
              << hybridsim::config_key_table();
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "config_doc_tool: " << argv[2] << ": " << e.what() << "\n";
    return 2;
  }
}
