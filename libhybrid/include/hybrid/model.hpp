#pragma once
// The model concept: a hybrid system
//
//   x' = f(x)   x ∈ C        x⁺ ∈ G(x)   x ∈ D
//
// is a plain struct with
//
//   static constexpr int dim;                 state dimension n
//   Vec<n> flow(const Vec<n>& x) const;       f
//   jump(const Vec<n>& x) const;              G: one Vec<n>, or a range of Vec<n>
//                                             (a set-valued jump map)
//   Set<n> flow_set() const;                  C
//   Set<n> jump_set() const;                  D
//
// and, detected when present,
//
//   static constexpr std::array<std::string_view, n> components;   names for
//                                             CSV headers and summaries.
//   void check_initial_state(const Vec<n>& x) const;   throws InvalidArgument
//                                             for initial states the model refuses.
//
// Discrete variables and timers are ordinary components with zero (or unit)
// flow, as in the automata of the paper.
//
// C and D may read only components 0 .. n−1: a set that reads past the state
// is refused when the runnable model is built (RunnableModelT), and a
// constant index written at_least<n>(i, c) is checked at compile time
// (state_set.hpp).
#include <array>
#include <concepts>
#include <ranges>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hybrid/state_set.hpp"
#include "hybrid/vec.hpp"

namespace hybrid {

template <class M>
concept HybridModel = requires(const M& m, const Vec<M::dim>& x) {
  requires M::dim >
  0;
  { m.flow(x) } -> std::convertible_to<Vec<M::dim>>;
  m.jump(x);
  { m.flow_set() } -> std::convertible_to<StateSet>;
  { m.jump_set() } -> std::convertible_to<StateSet>;
};

template <class M>
concept HasComponentNames = requires {
  { M::components.size() } -> std::convertible_to<std::size_t>;
  requires M::components.size() == static_cast<std::size_t>(M::dim);
};

// A jump map returning one successor (single-valued G).
template <class M>
concept SingleValuedJump = requires(const M& m, const Vec<M::dim>& x) {
  { m.jump(x) } -> std::convertible_to<Vec<M::dim>>;
};

// A jump map returning a range of successors (set-valued G).
template <class M>
concept SetValuedJump = !SingleValuedJump<M> && requires(const M& m, const Vec<M::dim>& x) {
  requires std::ranges::input_range<decltype(m.jump(x))>;
  requires std::convertible_to<std::ranges::range_value_t<decltype(m.jump(x))>, Vec<M::dim>>;
};

template <HybridModel M>
std::vector<std::string> component_names() {
  std::vector<std::string> names;
  if constexpr (HasComponentNames<M>) {
    for (const auto& n : M::components) names.emplace_back(n);
  } else {
    for (int i = 0; i < M::dim; ++i) names.push_back("x" + std::to_string(i + 1));
  }
  return names;
}

// All successors G(x), as a vector (one element for a single-valued map).
// Called once per jump, never in the flow's hot loop. (Relay models use it
// too, so it asks only for a jump map.)
template <class M>
requires SingleValuedJump<M> || SetValuedJump<M> std::vector<Vec<M::dim>> jump_successors(const M& model,
                                                                                          const Vec<M::dim>& x) {
  if constexpr (SingleValuedJump<M>) {
    return {Vec<M::dim>(model.jump(x))};
  } else {
    static_assert(SetValuedJump<M>, "jump(x) must return a Vec<dim> or a range of Vec<dim>");
    std::vector<Vec<M::dim>> out;
    for (const auto& y : model.jump(x)) out.emplace_back(y);
    return out;
  }
}

}  // namespace hybrid
