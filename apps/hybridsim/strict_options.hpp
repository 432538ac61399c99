#pragma once
#include <cmath>
// Every option of every command is bound through these, so that CLI11
// never converts a value itself: its conversions differ from ours (strtold
// then a cast turns 1e400 into inf, an unsigned option wraps 2^64 around,
// a flag's value goes through std::stoll, which throws std::invalid_argument
// past every handler). The text goes to the one parser of cli_values.hpp
// instead, whose failures are hybrid::InvalidArgument with one line (exit 2).
//
// An option may be given once (CLI11's MultiOptionPolicy::Throw): a second
// value is an error, never a silent "last one wins". The help keeps CLI11's
// type names (FLOAT, INT, UINT, TEXT).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "hybrid/errors.hpp"
#include "hybridsim/cli_values.hpp"

namespace hybridsim {

// The value of `text` for an option of type T named `flag`.
template <class T>
T option_value(const std::string& text, const std::string& flag, bool nan_to_the_check = false) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(option_number(text, flag, nan_to_the_check));
  } else if constexpr (std::is_unsigned_v<T>) {
    // Up to 2^63 − 1, as a run file's integers (TOML's and JSON's int64).
    return static_cast<T>(option_integer(text, flag, 0, std::numeric_limits<std::int64_t>::max()));
  } else if constexpr (std::is_integral_v<T>) {
    return static_cast<T>(option_integer(text, flag, std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
  } else {
    static_assert(std::is_same_v<T, std::string>, "an option holds a number or a text");
    return text;
  }
}

template <class T>
const char* option_type_name() {
  if constexpr (std::is_floating_point_v<T>) return "FLOAT";
  if constexpr (std::is_unsigned_v<T>) return "UINT";
  if constexpr (std::is_integral_v<T>) return "INT";
  return "TEXT";
}

// `flag` ("--rtol", or a positional's name) bound to `value`, written only
// when given (what the override rule of merge_command_line relies on).
// `check(value, text)` may refuse a parsed value (InvalidArgument) before it
// is stored.
template <class T, class Check>
CLI::Option* add_checked_value_option(CLI::App& app, const std::string& flag, T& value, const std::string& help,
                                      Check check, bool nan_to_the_check = false) {
  return app
      .add_option_function<std::string>(
          flag,
          [&value, flag, nan_to_the_check, check](const std::string& text) {
            const T v = option_value<T>(text, flag, nan_to_the_check);
            check(v, text);
            value = v;
          },
          help)
      ->type_name(option_type_name<T>())
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
}
template <class T>
CLI::Option* add_value_option(CLI::App& app, const std::string& flag, T& value, const std::string& help,
                              bool nan_to_the_check = false) {
  return add_checked_value_option(
      app, flag, value, help, [](const T&, const std::string&) {}, nan_to_the_check);
}

// A finite number ≥ 0: an infinite tolerance would turn every failing
// sample into "holds", a negative one fail every sample, and a negative
// rate is the "not given" of CheckArguments (the certificate's own c).
inline CLI::Option* add_nonnegative_option(CLI::App& app, const std::string& flag, double& value,
                                           const std::string& help) {
  return add_checked_value_option(app, flag, value, help, [flag](double v, const std::string& text) {
    if (!std::isfinite(v) || v < 0.0) throw hybrid::InvalidArgument(flag + " = " + text + ": must be finite and >= 0");
  });
}

// A file or folder name: the empty name is refused.
inline CLI::Option* add_path_option(CLI::App& app, const std::string& flag, std::string& path,
                                    const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag, [&path, flag](const std::string& text) { path = option_path(text, flag); }, help)
      ->type_name("TEXT")
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
}

// "A,B" (CLI11 splits at the comma): each element through the parser, as
// "FLAG" element k.
template <class T>
CLI::Option* add_pair_option(CLI::App& app, const std::string& flag, std::vector<T>& values, const std::string& help) {
  return app
      .add_option_function<std::vector<std::string>>(
          flag,
          [&values, flag](const std::vector<std::string>& texts) {
            values.clear();
            for (const auto& t : texts) values.push_back(option_value<T>(t, flag));
          },
          help)
      ->delimiter(',')
      ->expected(2)
      ->type_name(option_type_name<T>());
}

// A boolean flag: `--flag` or `--flag=true|false` (the words of a run
// file's booleans; CLI11 alone would also take yes, on, 1, ...). A
// repeated flag is refused.
inline CLI::Option* add_boolean_flag(CLI::App& app, const std::string& flag, bool& value, const std::string& help) {
  return app.add_flag(flag, value, help)
      ->check(CLI::Validator(
          [flag](std::string& text) {
            if (text == "true" || text == "false") return std::string();
            throw hybrid::InvalidArgument(flag + " = " + text + " is invalid: must be true or false");
          },
          ""))
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
}

}  // namespace hybridsim
