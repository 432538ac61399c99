// libFuzzer target for hybridsim's command line: the fuzz input is split into
// argv words (at spaces, tabs and newlines) and handed to hybridsim_main with
// stdout and stderr going to string streams. It must never crash, hang or
// leak; every exception must be caught by hybridsim_main, and bad input must
// never be reported as an internal error (exit status 1 with "internal
// error": a program failure, not a message naming the input's problem).
//
// Inputs that would run long (huge spans, tiny steps, large explorations,
// many samples; `paper` and `plot` altogether) are skipped before
// hybridsim_main is called: the target is about parsing and validation, not
// about the simulator's speed. Words with a
// '/' are skipped too, so --out/--summary only ever write (and arc only
// reads) files in the working directory.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "harness_outcome.hpp"
#include "hybridsim/run_command.hpp"

namespace {

std::vector<std::string> split_words(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words;
  std::string cur;
  bool in_word = false;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      if (in_word) words.push_back(cur);
      cur.clear();
      in_word = false;
    } else {
      cur.push_back(c);
      in_word = true;
    }
  }
  if (in_word) words.push_back(cur);
  return words;
}

double number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end == s.c_str() ? std::nan("") : v;
}

// The value of option `name` in word k ("--name=V" or "--name V"), if any.
bool option_value(const std::vector<std::string>& w, std::size_t k, const std::string& name, std::string& value) {
  if (w[k] == name) {
    if (k + 1 >= w.size()) return false;
    value = w[k + 1];
    return true;
  }
  if (w[k].rfind(name + "=", 0) == 0) {
    value = w[k].substr(name.size() + 1);
    return true;
  }
  return false;
}

// Two comma-separated numbers; false unless both parse.
bool span(const std::string& v, double& a, double& b) {
  const auto comma = v.find(',');
  if (comma == std::string::npos) return false;
  a = number(v.substr(0, comma));
  b = number(v.substr(comma + 1));
  return std::isfinite(a) && std::isfinite(b);
}

// True when the command would be cheap enough to run inside the fuzzer.
bool affordable(const std::vector<std::string>& w) {
  // `paper` computes the paper's figures (minutes) and `plot` runs a Python
  // script in a child process: not for a fuzzer, wherever the word appears.
  // `certify` runs the SDP solver in a child process too (seconds).
  for (const auto& word : w) {
    if (word == "paper" || word == "plot" || word == "certify") return false;
  }
  const bool compare = !w.empty() && w[0] == "compare";
  const bool check = !w.empty() && w[0] == "check";
  bool few_samples = false;
  const double max_span = compare ? 5.0 : 50.0;
  bool explore = false, prove = false, few_boxes = false;
  double jspan_end = 1000.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    std::string v;
    double a = 0, b = 0;
    if (w[k] == "--explore" || w[k].rfind("--explore=", 0) == 0) explore = true;
    if (option_value(w, k, "--tspan", v)) {
      // Unparsable spans are rejected by hybridsim itself: let them through.
      if (span(v, a, b) && std::abs(b - a) > max_span) return false;
      if (v.find("inf") != std::string::npos || v.find("INF") != std::string::npos ||
          v.find("Inf") != std::string::npos) {
        return false;
      }
    }
    if (option_value(w, k, "--jspan", v) && span(v, a, b)) {
      if (b - a > 5000.0) return false;
      jspan_end = b;
    }
    if (option_value(w, k, "--dt", v) && number(v) < (compare ? 1e-3 : 1e-4)) return false;
    if (option_value(w, k, "--max-step", v) && number(v) < 1e-4) return false;
    if (option_value(w, k, "--interior-samples", v) && number(v) > 20) return false;
    if (option_value(w, k, "--max-solutions", v) && number(v) > 64) return false;
    if ((option_value(w, k, "--rtol", v) || option_value(w, k, "--atol", v)) && number(v) < 1e-13) return false;
    // --prove examines up to 400000 cells per region by default.
    if (w[k] == "--prove" || w[k].rfind("--prove=", 0) == 0) prove = true;
    if (option_value(w, k, "--prove-boxes", v) && number(v) <= 1000) few_boxes = true;
    if (option_value(w, k, "--samples", v)) {
      if (number(v) > 2000) return false;
      few_samples = true;
    }
  }
  if (explore && jspan_end > 30) return false;
  if (check && !few_samples) return false;  // the default is 100000 samples
  if (prove && !few_boxes) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hybrid_fuzz::last_input_exercised = false;
  if (size > 1024) return 0;
  const std::vector<std::string> words = split_words(data, size);
  if (words.size() > 48) return 0;
  for (const auto& word : words) {
    if (word.find('/') != std::string::npos) return 0;
  }
  if (!affordable(words)) return 0;
  hybrid_fuzz::last_input_exercised = true;
  std::ostringstream out, err;
  const int status = hybridsim::hybridsim_main(words, out, err);
  if (status == 1 && err.str().find("internal error") != std::string::npos) {
    std::fprintf(stderr, "bad input reported as an internal error:\n%s", err.str().c_str());
    std::abort();
  }
  // 3: a check that decided nothing (undecided), a documented outcome.
  if (status != 0 && status != 1 && status != 2 && status != 3 && status != 130) {
    std::fprintf(stderr, "unexpected exit status %d\n", status);
    std::abort();
  }
  return 0;
}
