#pragma once
// Sets as boolean formulas over atoms {x : g(x) >= 0}.
//
//   S ::= ℝⁿ | ∅ | {g(x) ≥ 0} | S ∧ S | S ∨ S | ¬S
//
// The same description answers "is x in S?" (with a tolerance) and supplies
// the event functions of the simulator: every atom g is a guard whose zero
// crossings are located, so nothing is ever located on a boolean indicator.
//
// Sets of hybrid systems are closed (the hybrid basic conditions), so the
// negation of an atom is its closed complement: ¬{g ≥ 0} = {−g ≥ 0}. Negations
// are pushed to the atoms when a formula is built (negation normal form),
// which keeps "within tolerance" meaningful: x ∈_tol S replaces every atom
// g ≥ 0 by g ≥ −tol, i.e. it is membership in an inflated set.
//
// An equality g(x) = 0 (a thin set such as v = 0) is the pair g ≥ 0 ∧ −g ≥ 0;
// a located crossing of either atom lands within tolerance of it.
//
// `Set<N>` is an alias: the dimension documents the model, the set itself
// reads states through a pointer (one compiled copy for every dimension).
// So a set cannot know at compile time that it reads past the state; two
// checks stand in for that (a component past the state is an out-of-bounds
// read, not an error the simulator would notice):
//   - at run time, always: every atom records how many leading components
//     it reads (a bound x[i]: i + 1; an atom over Vec<N>: N; a raw
//     `const double*` atom: unknown), and require_components(n, ...) refuses
//     a set that reads more than n (the runnable models call it when built);
//   - at compile time, where the index is a constant: at_least<N>(i, c) and
//     the other bounds with the dimension given take a Component<N>, whose
//     consteval constructor does not compile for i outside [0, N).
//
// Sets of hybrid time (HyEQ's C and D over (x, t, j)). A set that reads t or
// j is evaluated at the extended point (x_0 … x_{N−1}, t, j) of N + 2
// values: t is component N, j component N + 1 (a double holding an
// integer). So an atom of t is an ordinary atom of component N, and the
// bounds time_at_least<N>(c), jump_count_at_most<N>(c), ... are inline
// component bounds like any other; a callable g(const Vec<N>& x, double t,
// long j) is a general atom. Such atoms mark the set reads_hybrid_time():
// the engine then builds the extended point (and only then: the sets of
// other models are evaluated at x itself, as before), and
// require_components(n) accepts them only with N = n.
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hybrid/vec.hpp"

namespace hybrid {

class StateSet {
 public:
  using AtomFunction = std::function<double(const double* x)>;
  // g(x, t, j) on a state of `dim` components (the raw form of a set of
  // hybrid time).
  using TimedAtomFunction = std::function<double(const double* x, double t, long j)>;

  StateSet();  // ℝⁿ

  static StateSet everything();
  static StateSet nothing();
  // {x : g(x) >= 0}; `name` appears in event logs and descriptions.
  static StateSet atom(std::string name, AtomFunction g);
  // The same for a g that reads x[0 .. reads): the run-time dimension check
  // (require_components) then knows it.
  static StateSet atom(std::string name, AtomFunction g, int reads);

  // {(x, t, j) : g(x, t, j) >= 0} for a state of `dim` components.
  static StateSet atom(std::string name, TimedAtomFunction g, int dim);

  // An atom from a callable taking `const Vec<N>&`, or `(const Vec<N>&,
  // double t, long j)` for a set of hybrid time (the dimension is deduced).
  template <class F>
  requires(!std::is_invocable_v<F, const double*> &&
           !std::is_invocable_v<F, const double*, double, long>) static StateSet atom(std::string name, F g);

  friend StateSet operator&&(const StateSet& a, const StateSet& b);
  friend StateSet operator||(const StateSet& a, const StateSet& b);
  friend StateSet operator!(const StateSet& a);

  // Membership with every atom relaxed to g(x) >= -tol. Inline: the
  // time-stepping loop asks it twice per step.
  bool contains(const double* x, double tol) const {
    int pc = entry_;
    while (pc >= 0) {
      const Step& s = program_[pc];
      pc = step_value(s, x) >= -tol ? s.if_true : s.if_false;
    }
    return pc == kTrue;
  }
  template <class Derived>
  bool contains(const Eigen::MatrixBase<Derived>& x, double tol = 0.0) const {
    const Eigen::Matrix<double, Derived::RowsAtCompileTime, 1> copy = x;
    return contains(copy.data(), tol);
  }

  // Membership from given atom truth values (truth[i] for atom i, as it
  // stands in the formula): the simulator decides with its tracked truths.
  bool contains_truths(const char* truth) const;
  // The set's margin from atom values r_i (r_i ≥ 0: atom i holds): the
  // formula with ∧ as min and ∨ as max, so margin ≥ 0 exactly when
  // contains_truths(r ≥ 0) (the formula is monotone in its atoms), and the
  // margin is continuous where the r_i are. "Everything" is +max, "nothing"
  // −max (finite, for a root finder's arithmetic).
  double margin(const double* r) const;
  // The margin as a flat program, with the atoms whose truth is known for a
  // while folded away (fixed[i]: +1 atom i holds, −1 it does not, 0 it may
  // change): a ∧ false is false, a ∧ true is a, and so on. A root finder
  // evaluates it at every step; the automata's mode atoms (q = 0, …) fold
  // most of their formulas away.
  struct MarginProgram {
    enum Code { atom, min, max, constant };
    struct Op {
      Code code;
      int atom;      // for `atom`
      double value;  // for `constant`
    };
    std::vector<Op> ops;
    mutable std::vector<double> stack;
  };
  void fold_margin(const signed char* fixed, MarginProgram& out) const;
  static double run_margin(const MarginProgram& program, const double* r);

  int atom_count() const { return static_cast<int>(atoms_.size()); }
  // Value of atom i at x, with the atom's sign as it stands in the formula
  // (a negated atom reports −g).
  double atom_value(int i, const double* x) const;
  // Atom i as a component or product bound, for callers that evaluate all
  // atoms at once (the simulator, at every step): with y = x[component], or
  // x[component]·x[factor] when factor ≥ 0, atom_value(i, x) is
  // g = upper ? bound − y : y − bound, negated when `negated`. False for a
  // general atom (its value is only available through atom_value).
  struct BoundForm {
    int component = -1, factor = -1;
    double bound = 0.0;
    bool upper = false, negated = false;
    bool operator==(const BoundForm&) const = default;
  };
  bool bound_form(int i, BoundForm& out) const {
    const Atom& a = atoms_[i];
    if (a.component < 0) return false;
    out = BoundForm{a.component, a.factor, a.bound, a.upper, a.negated};
    return true;
  }
  // The atom as it stands in the formula ("not(...)" for a negated one).
  std::string atom_name(int i) const;
  // True for the two atoms of an equality (equal_to): the simulator gives
  // them the membership tolerance, since a state on a thin set such as v = 0
  // sits there only up to rounding.
  bool atom_is_thin(int i) const { return atoms_[i].thin; }
  // The set with all its atoms marked thin (what equal_to returns).
  StateSet as_thin() const;
  bool is_everything() const;
  bool is_nothing() const;
  // The formula in words, e.g. "(x[0] >= 0) and (x[1] <= 0)".
  std::string describe() const;
  // The same with component bounds named by `components` (the model's
  // component names), e.g. "(height >= 0) and (velocity <= 0)". Other atoms
  // keep their own names.
  std::string describe(const std::vector<std::string>& components) const;
  std::string atom_name(int i, const std::vector<std::string>& components) const;

  // Some atom reads hybrid time (t or j, at components n and n + 1).
  bool reads_hybrid_time() const;
  // The set with atom i marked as reading hybrid time at components dim and
  // dim + 1 (what time_at_least and friends return for their one atom).
  StateSet reading_hybrid_time(int dim) const;

  // How many leading state components the set reads at least (the largest
  // component index of its atoms, plus 1; 0 for ℝⁿ, ∅, or atoms over a raw
  // pointer, whose reads are not known).
  int components_read() const;
  // Throws InvalidArgument when the set reads past a state of `dim`
  // components, naming `what` (e.g. "model ramp: flow set C"), the index and
  // the atom. An atom of hybrid time may read dim + 2 components, and must
  // have been written for a state of exactly `dim` components (else its t
  // would be a state component).
  void require_components(int dim, const std::string& what) const;

  // {X : map(X) ∈ S}, the set seen through a map z = map(X) of dimension
  // z_dim: every atom g becomes g ∘ map, named prefix + its name. This is how
  // an interconnection sees a subsystem's set over (x_k, u_k) from the
  // composite state. A set of hybrid time over z reads z_dim + 2 values: the
  // map must then write (z, t, j) (the caller's business). With
  // X_reads_time_at >= 0 the pulled-back set reads hybrid time itself, at
  // components X_reads_time_at and X_reads_time_at + 1 of X (the composite's
  // extended point: an exogenous input u(t) in z).
  using StateMap = std::function<void(const double* X, double* z)>;
  StateSet pulled_back(std::shared_ptr<const StateMap> map, int z_dim, const std::string& prefix,
                       int X_reads_time_at = -1) const;

 private:
  struct Atom {
    std::string name;
    AtomFunction g;
    bool negated = false;
    bool thin = false;  // one half of an equality g = 0
    // A component bound (at_least / at_most): g(x) = x[component] − bound, or
    // bound − x[component] when upper, evaluated inline (the same formula as
    // g, without the std::function call). −1: a general atom, call g.
    // With factor ≥ 0, a product bound (product_at_least / product_at_most):
    // x[component] · x[factor] in place of x[component].
    int component = -1;
    int factor = -1;
    double bound = 0.0;
    bool upper = false;
    // Leading components read (see components_read); 0: not known.
    int reads = 0;
    // ≥ 0: the atom reads hybrid time, t at this component and j at the next
    // (it is the state dimension the atom was written for).
    int time_at = -1;
  };
  std::string atom_text(const Atom& a, const std::vector<std::string>* components) const;
  // The formula compiled to short-circuit code, so membership is a loop
  // instead of a recursive walk: step k tests its atom and continues at
  // if_true or if_false, a step index or one of kTrue / kFalse. The atoms are
  // tested in the same order as the recursive && / || would test them.
  // A component or product bound is copied into its step, so membership
  // reads no Atom and calls no std::function for it; component < 0: a
  // general atom, through atom_value. The bound's orientation and negation
  // are one sign: sign·(y − bound) is atom_value's g (bound − y for an upper
  // bound: IEEE subtraction is exactly antisymmetric) up to the sign of a
  // zero, which g ≥ −tol does not see.
  struct Step {
    int atom;
    int if_true;
    int if_false;
    int component = -1;
    int factor = -1;
    double bound = 0.0;
    double sign = 1.0;
  };
  double step_value(const Step& s, const double* x) const {
    if (s.component < 0) return atom_value(s.atom, x);
    double y = x[s.component];
    if (s.factor >= 0) y = x[s.component] * x[s.factor];
    return s.sign * (y - s.bound);
  }
  static constexpr int kTrue = -1, kFalse = -2;
  enum class Kind { all, none, atom, conjunction, disjunction };
  struct Node {
    Kind kind = Kind::all;
    int atom = -1;
    int lhs = -1;
    int rhs = -1;
  };

  friend StateSet at_least(int component, double value);
  friend StateSet at_most(int component, double value);
  friend StateSet product_at_least(int i, int k, double value, std::string name);
  friend StateSet product_at_most(int i, int k, double value, std::string name);
  void mark_bound(int component, double value, bool upper, int factor = -1);  // of the single atom of *this

  static StateSet combine(Kind kind, const StateSet& a, const StateSet& b);
  int compile(int node, int if_true, int if_false);  // emits node's code, returns its entry
  void compile();                                    // rebuilds program_ from nodes_
  bool eval_truths(int node, const char* truth) const;
  double eval_margin(int node, const double* r) const;
  int fold(int node, const signed char* fixed, std::vector<MarginProgram::Op>& ops) const;
  std::string describe(int node, const std::vector<std::string>* components) const;
  int append(const StateSet& other);  // returns the root of `other` in *this

  std::vector<Atom> atoms_;
  std::vector<Node> nodes_;
  int root_ = 0;
  std::vector<Step> program_;
  int entry_ = kTrue;
};

template <int N>
using Set = StateSet;

namespace detail {
template <class T>
struct call_argument;
template <class C, class R, class A>
struct call_argument<R (C::*)(A) const> {
  using type = std::remove_cvref_t<A>;
};
template <class C, class R, class A>
struct call_argument<R (C::*)(A)> {
  using type = std::remove_cvref_t<A>;
};
template <class C, class R, class A>
struct call_argument<R (C::*)(A, double, long) const> {
  using type = std::remove_cvref_t<A>;
};
}  // namespace detail

template <class F>
requires(!std::is_invocable_v<F, const double*> &&
         !std::is_invocable_v<F, const double*, double, long>) StateSet StateSet::atom(std::string name, F g) {
  using Arg = typename detail::call_argument<decltype(&F::operator())>::type;
  static_assert(Arg::RowsAtCompileTime > 0 && Arg::ColsAtCompileTime == 1, "an atom takes the state as const Vec<N>&");
  constexpr int n = Arg::RowsAtCompileTime;
  if constexpr (std::is_invocable_v<F, const Arg&, double, long>) {
    // x, then t and j from the extended point (x, t, j).
    return atom(std::move(name), TimedAtomFunction([g = std::move(g)](const double* x, double t, long j) {
                  return static_cast<double>(g(Arg(Eigen::Map<const Arg>(x)), t, j));
                }),
                n);
  } else {
    StateSet s = atom(std::move(name), AtomFunction([g = std::move(g)](const double* x) {
                        return static_cast<double>(g(Arg(Eigen::Map<const Arg>(x))));
                      }));
    s.atoms_.front().reads = n;  // it maps N components
    return s;
  }
}

// Component bounds, the most common atoms: x[i] >= c, x[i] <= c, x[i] = c.
StateSet at_least(int component, double value);
StateSet at_most(int component, double value);
StateSet equal_to(int component, double value);
// Products of two components, x[i]·x[k] >= c and x[i]·x[k] <= c (the
// friction loops' φσ ≥ 0, the automata's q v ≥ 0): g(x) = x[i]·x[k] − c and
// c − x[i]·x[k], evaluated inline like the component bounds. `name` is the
// atom's name in descriptions and event logs ("phi sigma >= 0").
StateSet product_at_least(int i, int k, double value, std::string name);
StateSet product_at_most(int i, int k, double value, std::string name);
inline StateSet everywhere() { return StateSet::everything(); }

// Bounds of hybrid time for a model of N state components: t ≥ c, t ≤ c,
// j ≥ c, j ≤ c, inline component bounds of the extended point (t is its
// component N, j its component N + 1), named "t >= c" etc.
StateSet time_at_least(int dim, double value);
StateSet time_at_most(int dim, double value);
StateSet jump_count_at_least(int dim, double value);
StateSet jump_count_at_most(int dim, double value);
template <int N>
StateSet time_at_least(double value) {
  return time_at_least(N, value);
}
template <int N>
StateSet time_at_most(double value) {
  return time_at_most(N, value);
}
template <int N>
StateSet jump_count_at_least(double value) {
  return jump_count_at_least(N, value);
}
template <int N>
StateSet jump_count_at_most(double value) {
  return jump_count_at_most(N, value);
}
inline StateSet nowhere() { return StateSet::nothing(); }

// Reached only by a constant evaluation of Component<N> with a bad index:
// a call to a non-constexpr function there makes the program ill-formed,
// and the compiler's message names this function.
inline void component_index_out_of_range() {}

// A component index of an N-dimensional state, checked when the program is
// compiled: Component<2>{2} does not compile. Converts implicitly from a
// constant (an enumerator such as BouncingBall::height, or a literal), so
// `at_least<dim>(height, 0.0)` reads like the unchecked at_least.
template <int N>
struct Component {
  consteval Component(int i) : index(i) {
    if (i < 0 || i >= N) component_index_out_of_range();
  }
  int index;
};

// The component bounds with the state dimension N given: the same sets as
// the unchecked forms, with each index checked against N at compile time.
template <int N>
StateSet at_least(Component<N> i, double value) {
  return at_least(i.index, value);
}
template <int N>
StateSet at_most(Component<N> i, double value) {
  return at_most(i.index, value);
}
template <int N>
StateSet equal_to(Component<N> i, double value) {
  return equal_to(i.index, value);
}
template <int N>
StateSet product_at_least(Component<N> i, Component<N> k, double value, std::string name) {
  return product_at_least(i.index, k.index, value, std::move(name));
}
template <int N>
StateSet product_at_most(Component<N> i, Component<N> k, double value, std::string name) {
  return product_at_most(i.index, k.index, value, std::move(name));
}

}  // namespace hybrid
