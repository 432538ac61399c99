#pragma once
// Where the value of a declared `run` option lives (run_option_schema.hpp):
// a field of RunArguments itself (own), or a field of one of the library's
// options structs that RunArguments holds (simulation, moreau, explore).
// Every consumer of the declarations (CLI11, the run-file reader, the
// summary's echo, the docs' table) reads and writes the value through its
// OptionField, so no code copies an option from RunArguments into the
// library's struct, and an option's default is the library's own
// initializer.
//
// A choice option carries its text↔value table here, once: CLI11's check,
// the run file's choice check, the summary's echo and the docs' choices
// all come from it.
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hybrid/enum_names.hpp"
#include "hybridsim/run_options.hpp"

namespace hybridsim {

// One choice of a choice option: its text (command line, run file, docs,
// summary) and the value it stands for.
template <class T>
struct Choice {
  std::string text;
  T value;
};

// The choices of an enumeration whose names the library declares
// (hybrid/enum_names.hpp), in the library's order.
template <class E>
std::vector<Choice<E>> choices_of(std::span<const hybrid::EnumName<E>> names) {
  std::vector<Choice<E>> out;
  for (const auto& n : names) out.push_back({std::string(n.name), n.value});
  return out;
}

// What a choice option chooses among: T itself, or E for an option held as
// std::optional<E> (unset: a rule of its own, e.g. the model's priority).
template <class T>
struct chosen_type {
  using type = T;
};
template <class E>
struct chosen_type<std::optional<E>> {
  using type = E;
};

// A number that may be unset, where unset is a rule of its own (e.g.
// SimulationOptions::set_tolerance: unset = scaled per atom).
template <class T>
inline constexpr bool is_optional_number_v = std::is_same_v<T, std::optional<double>>;

// A field of RunArguments; nothing of the library checks it.
template <class T>
struct OwnMember {
  T RunArguments::*member;
  T& operator()(RunArguments& a) const { return a.*member; }
  const T& operator()(const RunArguments& a) const { return a.*member; }
  static void validate(const RunArguments&) {}
  static constexpr bool checked_by_library = false;
};

// A field of the library's options struct S held by RunArguments: S's own
// validate() is the option's range check.
template <class S, class T>
struct LibraryMember {
  S RunArguments::*options;
  T S::*member;
  T& operator()(RunArguments& a) const { return (a.*options).*member; }
  const T& operator()(const RunArguments& a) const { return (a.*options).*member; }
  void validate(const RunArguments& a) const { (a.*options).validate(); }
  static constexpr bool checked_by_library = true;  // a NaN meets S::validate(), which names the field
};

template <class T, class At>
struct OptionField {
  using value_type = T;
  using choice_type = typename chosen_type<T>::type;

  At at;
  std::vector<Choice<choice_type>> choices = {};  // empty: not a choice option
  // An optional number: what leaving it unset means ("scaled per atom"),
  // the docs' default text when the library's initializer is unset.
  std::string unset_text = {};

  T& of(RunArguments& a) const { return at(a); }
  const T& of(const RunArguments& a) const { return at(a); }
  // The library's check of the struct the field belongs to (SimulationOptions::validate(), ...).
  void validate(const RunArguments& a) const { at.validate(a); }
  static constexpr bool checked_by_library = At::checked_by_library;

  bool is_choice() const { return !choices.empty(); }
  std::vector<std::string> choice_texts() const {
    std::vector<std::string> texts;
    for (const auto& c : choices) texts.push_back(c.text);
    return texts;
  }
  // The value of `text`; null for a text that is not a choice.
  const choice_type* value_of(const std::string& text) const {
    for (const auto& c : choices) {
      if (c.text == text) return &c.value;
    }
    return nullptr;
  }
  // The text of `value` ("" for a value outside the table).
  std::string text_of(const choice_type& value) const {
    for (const auto& c : choices) {
      if (c.value == value) return c.text;
    }
    return {};
  }
};

// The declarations' spelling: own(&RunArguments::x0),
// in_simulation(&hybrid::SimulationOptions::rtol),
// in_moreau(&hybrid::MoreauOptions::variant, {{"prox", hybrid::MoreauVariant::prox}, ...}).
template <class T>
OptionField<T, OwnMember<T>> own(T RunArguments::*member,
                                 std::vector<Choice<typename chosen_type<T>::type>> choices = {}) {
  return {{member}, std::move(choices)};
}
template <class T>
OptionField<T, LibraryMember<hybrid::SimulationOptions, T>> in_simulation(T hybrid::SimulationOptions::*member,
                                                                          std::vector<Choice<T>> choices = {}) {
  return {{&RunArguments::simulation, member}, std::move(choices)};
}
// A field held as std::optional<double>, with what unset means.
inline OptionField<std::optional<double>, LibraryMember<hybrid::SimulationOptions, std::optional<double>>>
in_simulation(std::optional<double> hybrid::SimulationOptions::*member, std::string unset_text) {
  return {{&RunArguments::simulation, member}, {}, std::move(unset_text)};
}
template <class T>
OptionField<T, LibraryMember<hybrid::MoreauOptions, T>> in_moreau(T hybrid::MoreauOptions::*member,
                                                                  std::vector<Choice<T>> choices = {}) {
  return {{&RunArguments::moreau, member}, std::move(choices)};
}
template <class T>
OptionField<T, LibraryMember<hybrid::ExploreLimits, T>> in_explore(T hybrid::ExploreLimits::*member) {
  return {{&RunArguments::explore_limits, member}};
}

// Shortest text that reads back as `v` (strtod), with an unpadded exponent
// and the shorter of fixed and scientific form (fixed on a tie): 1e-8,
// 0.5, 10, 1e-3, 0.30000000000000004; "∞" / "-∞" for the infinities.
std::string shortest_text(double v);

// The docs' default column for a field whose declaration does not spell
// it out: the value in a default RunArguments (the library's initializer),
// as `text` for a choice, shortest_text for a double (and for a set
// optional number; an unset one: its unset_text), digits for an integer,
// false/true for a boolean; "" when the type has no such text (a
// declaration must then give default_text; a test checks none is empty).
template <class F>
std::string default_text_of(const F& field) {
  using T = typename F::value_type;
  const RunArguments defaults;
  const T& v = field.of(defaults);
  if (field.is_choice()) {
    if constexpr (std::is_same_v<T, typename F::choice_type>) return "`" + field.text_of(v) + "`";
    return {};
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (is_optional_number_v<T>) {
    return v ? shortest_text(*v) : field.unset_text;
  } else if constexpr (std::is_floating_point_v<T>) {
    return shortest_text(v);
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  }
  return {};
}

}  // namespace hybridsim
