#pragma once
// The model concept: a hybrid system
//
//   x' = f(x)   x ∈ C        x⁺ ∈ G(x)   x ∈ D
//
// is a plain struct with
//
//   static constexpr int dim;                 state dimension n
//   Vec<n> flow(const Vec<n>& x) const;       f, or f(x, t), or f(x, t, j):
//     flow(const Vec<n>& x, double t) const, flow(const Vec<n>& x, double t, long j) const
//   jump(const Vec<n>& x) const;              G: one Vec<n>, or a range of Vec<n>
//                                             (a set-valued jump map), or
//     jump(const Vec<n>& x, double t, long j) const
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
// Data that depend on hybrid time (HyEQ v3's f(x, t, j)): the form of flow
// and jump is found at compile time (FlowReads / JumpReadsHybridTime below);
// the erased thunk calls exactly the one the model defines, so a model with
// flow(x) pays nothing for the others. A model defining several forms is
// refused (which one it means is ambiguous). Sets of (x, t, j): state_set.hpp
// (atoms over the extended point (x_0 … x_{n−1}, t, j)).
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

// Which arguments a model's flow map takes.
enum class FlowReads { x, x_t, x_t_j };

template <class M>
concept FlowOfX = requires(const M& m, const Vec<M::dim>& x) {
  { m.flow(x) } -> std::convertible_to<Vec<M::dim>>;
};
template <class M>
concept FlowOfXT = requires(const M& m, const Vec<M::dim>& x, double t) {
  { m.flow(x, t) } -> std::convertible_to<Vec<M::dim>>;
};
template <class M>
concept FlowOfXTJ = requires(const M& m, const Vec<M::dim>& x, double t, long j) {
  { m.flow(x, t, j) } -> std::convertible_to<Vec<M::dim>>;
};
// Exactly one form: a struct with flow(x) and flow(x, t) would leave open
// which one is f.
template <class M>
concept HasFlowMap = (int(FlowOfX<M>) + int(FlowOfXT<M>) + int(FlowOfXTJ<M>)) == 1;

template <class M>
concept JumpOfX = requires(const M& m, const Vec<M::dim>& x) {
  m.jump(x);
};
template <class M>
concept JumpReadsHybridTime = requires(const M& m, const Vec<M::dim>& x, double t, long j) {
  m.jump(x, t, j);
};
template <class M>
concept HasJumpMap = (JumpOfX<M> != JumpReadsHybridTime<M>);  // exactly one form of G

// (The parameter Vec<M::dim> asks for a constant dim first: ErasedModel's
// member dim makes the concept false, not the program ill-formed.)
template <class M>
concept HybridModel = requires(const M& m, const Vec<M::dim>&) {
  requires M::dim >
  0;
  requires HasFlowMap<M>;
  requires HasJumpMap<M>;
  { m.flow_set() } -> std::convertible_to<StateSet>;
  { m.jump_set() } -> std::convertible_to<StateSet>;
};

template <class M>
constexpr FlowReads flow_reads() {
  if constexpr (FlowOfXTJ<M>) {
    return FlowReads::x_t_j;
  } else if constexpr (FlowOfXT<M>) {
    return FlowReads::x_t;
  } else {
    return FlowReads::x;
  }
}

// f at (x, t, j) through the form the model defines.
template <class M>
Vec<M::dim> flow_at(const M& model, const Vec<M::dim>& x, double t, long j) {
  if constexpr (FlowOfXTJ<M>) {
    return model.flow(x, t, j);
  } else if constexpr (FlowOfXT<M>) {
    return model.flow(x, t);
  } else {
    return model.flow(x);
  }
}

// G at (x, t, j) through the form the model defines (what jump_successors
// ranges over).
template <class M>
decltype(auto) jump_at(const M& model, const Vec<M::dim>& x, double t, long j) {
  if constexpr (JumpReadsHybridTime<M>) {
    return model.jump(x, t, j);
  } else {
    return model.jump(x);
  }
}

template <class M>
concept HasComponentNames = requires {
  { M::components.size() } -> std::convertible_to<std::size_t>;
  requires M::components.size() == static_cast<std::size_t>(M::dim);
};

// A jump map returning one successor (single-valued G).
template <class M>
concept SingleValuedJump = requires(const M& m, const Vec<M::dim>& x) {
  { jump_at(m, x, 0.0, 0L) } -> std::convertible_to<Vec<M::dim>>;
};

// A jump map returning a range of successors (set-valued G).
template <class M>
concept SetValuedJump = !SingleValuedJump<M> && requires(const M& m, const Vec<M::dim>& x) {
  requires std::ranges::input_range<decltype(jump_at(m, x, 0.0, 0L))>;
  requires std::convertible_to<std::ranges::range_value_t<decltype(jump_at(m, x, 0.0, 0L))>, Vec<M::dim>>;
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

// All successors G(x, t, j), as a vector (one element for a single-valued
// map). Called once per jump, never in the flow's hot loop. (Relay models use
// it too, so it asks only for a jump map.)
template <class M>
requires SingleValuedJump<M> || SetValuedJump<M> std::vector<Vec<M::dim>> jump_successors(const M& model,
                                                                                          const Vec<M::dim>& x,
                                                                                          double t = 0.0, long j = 0) {
  if constexpr (SingleValuedJump<M>) {
    return {Vec<M::dim>(jump_at(model, x, t, j))};
  } else {
    static_assert(SetValuedJump<M>, "jump(x) must return a Vec<dim> or a range of Vec<dim>");
    std::vector<Vec<M::dim>> out;
    for (const auto& y : jump_at(model, x, t, j)) out.emplace_back(y);
    return out;
  }
}

}  // namespace hybrid
