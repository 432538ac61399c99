#pragma once
// Where `hybridsim run` writes: checks done before a run (so that a long
// run never ends with nothing written), the output folder, and the names of
// the files of several solutions.
#include <string>
#include <utility>
#include <vector>

namespace hybridsim {

// The directory of `path` must exist and be writable, and `path` must not be
// a directory; `option` names the option (or config key) in the message.
// "" and "-" pass.
void check_writable(const std::string& option, const std::string& path);

// An output flag (--out, --summary, --out-dir; also --out=VALUE) given an
// empty name, or followed by another flag (`--out --summary x` would write
// a file named "--summary"): refused, naming the flag. `args` are the words
// after the program's name.
void refuse_bad_output_words(const std::vector<std::string>& args);

// Every output must be a file of its own: none may be the same file as
// another output (a symbolic link, "./x" and "x" count as the same), an
// input of the run (`inputs`: its config file, the CSVs it reads), the
// program or a library it has loaded (a --plugin). Refused before anything
// runs; each output is {option, path}, "" and "-" are skipped.
void refuse_overwriting_inputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                               const std::vector<std::string>& inputs);

// --out-dir DIR: relative `out_csv` / `summary` go inside DIR; when neither
// is given they default to DIR/solution.csv and DIR/summary.json. DIR is
// created (with its parents) here. No DIR: nothing changes.
void apply_output_dir(const std::string& dir, std::string& out_csv, std::string& summary);

// The k-th of several solution files: FILE.csv → FILE.<k>.csv (FILE without
// .csv: FILE.<k>.csv too); the names --explore has always used.
std::string numbered_path(const std::string& path, std::size_t k);

}  // namespace hybridsim
