#include "hybrid/state_set.hpp"

#include "hybrid/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace hybrid {

StateSet::StateSet() : nodes_{Node{Kind::all}}, root_(0) {}

StateSet StateSet::everything() { return StateSet(); }

StateSet StateSet::nothing() {
  StateSet s;
  s.nodes_[0].kind = Kind::none;
  s.compile();
  return s;
}

StateSet StateSet::atom(std::string name, AtomFunction g) {
  StateSet s;
  s.atoms_.push_back(Atom{std::move(name), std::move(g), false});
  s.nodes_[0] = Node{Kind::atom, 0};
  s.compile();
  return s;
}

StateSet StateSet::atom(std::string name, AtomFunction g, int reads) {
  StateSet s = atom(std::move(name), std::move(g));
  s.atoms_.front().reads = reads;
  return s;
}

StateSet StateSet::atom(std::string name, TimedAtomFunction g, int dim) {
  if (dim <= 0) throw InvalidArgument("atom " + name + ": a set of hybrid time needs the state dimension (> 0)");
  // The extended point holds j as a double; it is an integer, so the cast is exact.
  StateSet s = atom(std::move(name), AtomFunction([g = std::move(g), dim](const double* p) {
                      return g(p, p[dim], static_cast<long>(p[dim + 1]));
                    }));
  s.atoms_.front().reads = dim + 2;
  s.atoms_.front().time_at = dim;
  return s;
}

bool StateSet::reads_hybrid_time() const {
  return std::any_of(atoms_.begin(), atoms_.end(), [](const Atom& a) { return a.time_at >= 0; });
}

StateSet StateSet::reading_hybrid_time(int dim) const {
  StateSet s = *this;
  // "x[n] >= 1" → "t >= 1": the extended point's components by their names.
  auto rename = [](std::string& name, const std::string& token, const std::string& by) {
    for (std::size_t pos = name.find(token); pos != std::string::npos; pos = name.find(token, pos + by.size())) {
      name.replace(pos, token.size(), by);
    }
  };
  for (Atom& a : s.atoms_) {
    a.time_at = dim;
    a.reads = std::max(a.reads, dim + 2);
    rename(a.name, "x[" + std::to_string(dim) + "]", "t");
    rename(a.name, "x[" + std::to_string(dim + 1) + "]", "j");
  }
  return s;
}

int StateSet::compile(int node, int if_true, int if_false) {
  const Node& n = nodes_[node];
  switch (n.kind) {
    case Kind::all:
      return if_true;
    case Kind::none:
      return if_false;
    case Kind::atom: {
      const Atom& a = atoms_[n.atom];
      program_.push_back(
          Step{n.atom, if_true, if_false, a.component, a.factor, a.bound, a.upper != a.negated ? -1.0 : 1.0});
      return static_cast<int>(program_.size()) - 1;
    }
    case Kind::conjunction: {  // a && b: b only when a holds
      const int rhs = compile(n.rhs, if_true, if_false);
      return compile(n.lhs, rhs, if_false);
    }
    case Kind::disjunction: {  // a || b: b only when a fails
      const int rhs = compile(n.rhs, if_true, if_false);
      return compile(n.lhs, if_true, rhs);
    }
  }
  return if_false;
}

void StateSet::compile() {
  program_.clear();
  entry_ = compile(root_, kTrue, kFalse);
}

int StateSet::append(const StateSet& other) {
  const int atom_offset = atom_count();
  const int node_offset = static_cast<int>(nodes_.size());
  atoms_.insert(atoms_.end(), other.atoms_.begin(), other.atoms_.end());
  for (Node n : other.nodes_) {
    if (n.atom >= 0) n.atom += atom_offset;
    if (n.lhs >= 0) n.lhs += node_offset;
    if (n.rhs >= 0) n.rhs += node_offset;
    nodes_.push_back(n);
  }
  return other.root_ + node_offset;
}

StateSet StateSet::combine(Kind kind, const StateSet& a, const StateSet& b) {
  // Constant folding keeps the atom list free of atoms that cannot matter
  // (they would only cost event evaluations).
  const bool conj = kind == Kind::conjunction;
  if (a.is_everything()) return conj ? b : a;
  if (b.is_everything()) return conj ? a : b;
  if (a.is_nothing()) return conj ? a : b;
  if (b.is_nothing()) return conj ? b : a;
  StateSet s;
  s.nodes_.clear();
  s.nodes_.push_back(Node{kind});
  const int lhs = s.append(a);
  const int rhs = s.append(b);
  s.nodes_[0].lhs = lhs;
  s.nodes_[0].rhs = rhs;
  s.root_ = 0;
  s.compile();
  return s;
}

StateSet operator&&(const StateSet& a, const StateSet& b) {
  return StateSet::combine(StateSet::Kind::conjunction, a, b);
}

StateSet operator||(const StateSet& a, const StateSet& b) {
  return StateSet::combine(StateSet::Kind::disjunction, a, b);
}

StateSet operator!(const StateSet& a) {
  // De Morgan down to the atoms; ¬{g ≥ 0} is the closed set {−g ≥ 0}.
  StateSet s = a;
  for (auto& at : s.atoms_) {
    at.negated = !at.negated;
  }
  for (auto& n : s.nodes_) {
    switch (n.kind) {
      case StateSet::Kind::all:
        n.kind = StateSet::Kind::none;
        break;
      case StateSet::Kind::none:
        n.kind = StateSet::Kind::all;
        break;
      case StateSet::Kind::conjunction:
        n.kind = StateSet::Kind::disjunction;
        break;
      case StateSet::Kind::disjunction:
        n.kind = StateSet::Kind::conjunction;
        break;
      case StateSet::Kind::atom:
        break;
    }
  }
  s.compile();
  return s;
}

double StateSet::atom_value(int i, const double* x) const {
  const Atom& a = atoms_[i];
  double g;
  if (a.component < 0) {
    g = a.g(x);
  } else {
    const double y = a.factor < 0 ? x[a.component] : x[a.component] * x[a.factor];
    g = a.upper ? a.bound - y : y - a.bound;
  }
  return a.negated ? -g : g;
}

bool StateSet::eval_truths(int node, const char* truth) const {
  const Node& n = nodes_[node];
  switch (n.kind) {
    case Kind::all:
      return true;
    case Kind::none:
      return false;
    case Kind::atom:
      return truth[n.atom] != 0;
    case Kind::conjunction:
      return eval_truths(n.lhs, truth) && eval_truths(n.rhs, truth);
    case Kind::disjunction:
      return eval_truths(n.lhs, truth) || eval_truths(n.rhs, truth);
  }
  return false;
}

bool StateSet::contains_truths(const char* truth) const { return eval_truths(root_, truth); }

double StateSet::eval_margin(int node, const double* r) const {
  const Node& n = nodes_[node];
  switch (n.kind) {
    case Kind::all:
      return std::numeric_limits<double>::max();
    case Kind::none:
      return -std::numeric_limits<double>::max();
    case Kind::atom:
      return r[n.atom];
    case Kind::conjunction:
      return std::min(eval_margin(n.lhs, r), eval_margin(n.rhs, r));
    case Kind::disjunction:
      return std::max(eval_margin(n.lhs, r), eval_margin(n.rhs, r));
  }
  return -std::numeric_limits<double>::max();
}

double StateSet::margin(const double* r) const { return eval_margin(root_, r); }

// Emits node's postfix code into ops, or returns its constant truth (+1,
// −1) with nothing emitted; 0 when code was emitted.
int StateSet::fold(int node, const signed char* fixed, std::vector<MarginProgram::Op>& ops) const {
  const Node& n = nodes_[node];
  switch (n.kind) {
    case Kind::all:
      return 1;
    case Kind::none:
      return -1;
    case Kind::atom:
      if (fixed[n.atom] != 0) return fixed[n.atom];
      ops.push_back({MarginProgram::atom, n.atom, 0.0});
      return 0;
    case Kind::conjunction:
    case Kind::disjunction: {
      const bool conj = n.kind == Kind::conjunction;
      const int absorbing = conj ? -1 : 1;  // false ∧ a = false, true ∨ a = true
      const std::size_t mark = ops.size();
      const int a = fold(n.lhs, fixed, ops);
      if (a == absorbing) return absorbing;
      const int b = fold(n.rhs, fixed, ops);
      if (b == absorbing) {
        ops.resize(mark);
        return absorbing;
      }
      if (a != 0 && b != 0) return a;  // both neutral
      if (a != 0 || b != 0) return 0;  // the neutral side drops out
      ops.push_back({conj ? MarginProgram::min : MarginProgram::max, -1, 0.0});
      return 0;
    }
  }
  return -1;
}

void StateSet::fold_margin(const signed char* fixed, MarginProgram& out) const {
  out.ops.clear();
  const int constant = fold(root_, fixed, out.ops);
  if (constant != 0) {
    const double big = std::numeric_limits<double>::max();
    out.ops.push_back({MarginProgram::constant, -1, constant > 0 ? big : -big});
  }
  out.stack.resize(out.ops.size());
}

double StateSet::run_margin(const MarginProgram& program, const double* r) {
  double* top = program.stack.data();  // one past the top
  for (const MarginProgram::Op& op : program.ops) {
    switch (op.code) {
      case MarginProgram::atom:
        *top++ = r[op.atom];
        break;
      case MarginProgram::constant:
        *top++ = op.value;
        break;
      case MarginProgram::min:
        --top;
        top[-1] = std::min(top[-1], top[0]);
        break;
      case MarginProgram::max:
        --top;
        top[-1] = std::max(top[-1], top[0]);
        break;
    }
  }
  return top[-1];
}

bool StateSet::is_everything() const { return nodes_[root_].kind == Kind::all; }
bool StateSet::is_nothing() const { return nodes_[root_].kind == Kind::none; }

namespace {
// "%g" is what `ostream << double` writes by default (precision 6), without
// building a stream for every atom of every model a run constructs.
std::string bound_name(const std::string& component, const char* op, double value) {
  char number[32];
  std::snprintf(number, sizeof number, "%g", value);
  std::string name = component;
  name.append(" ").append(op).append(" ").append(number);
  return name;
}
std::string bound_name(int component, const char* op, double value) {
  return bound_name("x[" + std::to_string(component) + "]", op, value);
}
}  // namespace

std::string StateSet::atom_text(const Atom& a, const std::vector<std::string>* components) const {
  // A component bound is renamed from its bound form, so a name such as
  // "x[1] >= 0" never has to be parsed back.
  const bool named =
      components && a.component >= 0 && a.factor < 0 && a.component < static_cast<int>(components->size());
  const std::string name = named ? bound_name((*components)[a.component], a.upper ? "<=" : ">=", a.bound) : a.name;
  return a.negated ? "not(" + name + ")" : name;
}

std::string StateSet::describe(int node, const std::vector<std::string>* components) const {
  const Node& n = nodes_[node];
  switch (n.kind) {
    case Kind::all:
      return "everything";
    case Kind::none:
      return "nothing";
    case Kind::atom:
      return atom_text(atoms_[n.atom], components);
    case Kind::conjunction:
      return "(" + describe(n.lhs, components) + " and " + describe(n.rhs, components) + ")";
    case Kind::disjunction:
      return "(" + describe(n.lhs, components) + " or " + describe(n.rhs, components) + ")";
  }
  return "";
}

std::string StateSet::describe() const { return describe(root_, nullptr); }
std::string StateSet::describe(const std::vector<std::string>& components) const {
  return describe(root_, &components);
}

std::string StateSet::atom_name(int i) const { return atom_text(atoms_[i], nullptr); }
std::string StateSet::atom_name(int i, const std::vector<std::string>& components) const {
  return atom_text(atoms_[i], &components);
}

int StateSet::components_read() const {
  int n = 0;
  for (const Atom& a : atoms_) n = std::max(n, a.reads);
  return n;
}

void StateSet::require_components(int dim, const std::string& what) const {
  for (int i = 0; i < atom_count(); ++i) {
    const Atom& a = atoms_[i];
    if (a.time_at >= 0 && a.time_at != dim) {
      throw InvalidArgument(what + " has the atom '" + atom_name(i) + "' of hybrid time written for a state of " +
                            std::to_string(a.time_at) + " components, but the state has " + std::to_string(dim));
    }
    if (a.reads <= (a.time_at >= 0 ? dim + 2 : dim)) continue;
    throw InvalidArgument(what + " reads component " + std::to_string(a.reads - 1) + " (atom '" + atom_name(i) +
                          "'), but the state has " + std::to_string(dim) + (dim == 1 ? " component" : " components"));
  }
}

StateSet StateSet::pulled_back(std::shared_ptr<const StateMap> map, int z_dim, const std::string& prefix,
                               int X_reads_time_at) const {
  std::string who = prefix;  // "firefly1: " → "firefly1"
  while (!who.empty() && (who.back() == ' ' || who.back() == ':')) who.pop_back();
  require_components(z_dim,
                     "a set of subsystem " + (who.empty() ? std::string("(unnamed)") : who) + " over (state, inputs)");
  StateSet s = *this;
  // Room for (z, t, j): a map may append hybrid time for a set of it (the
  // interconnection does when any set of the subsystem reads it).
  const int z_size = z_dim + 2;
  for (Atom& a : s.atoms_) {
    a.name = prefix + a.name;
    a.component = -1;  // the bound reads z = map(X), not X: go through g
    a.factor = -1;
    a.reads = X_reads_time_at >= 0 ? X_reads_time_at + 2 : 0;  // X through the map: not known
    a.time_at = X_reads_time_at;
    a.g = [g = a.g, map, z_dim = z_size](const double* X) {
      // A stack buffer for the usual small subsystems; nested
      // interconnections call this recursively, so no shared scratch space.
      constexpr int kSmall = 32;
      double small[kSmall];
      std::vector<double> large;
      double* z = small;
      if (z_dim > kSmall) {
        large.resize(z_dim);
        z = large.data();
      }
      (*map)(X, z);
      return g(z);
    };
  }
  s.compile();  // the steps must go through the pulled-back g
  return s;
}

StateSet at_least(int component, double value) {
  StateSet s = StateSet::atom(bound_name(component, ">=", value),
                              [component, value](const double* x) { return x[component] - value; });
  s.mark_bound(component, value, false);
  return s;
}

StateSet at_most(int component, double value) {
  StateSet s = StateSet::atom(bound_name(component, "<=", value),
                              [component, value](const double* x) { return value - x[component]; });
  s.mark_bound(component, value, true);
  return s;
}

void StateSet::mark_bound(int component, double value, bool upper, int factor) {
  Atom& a = atoms_.front();
  a.component = component;
  a.factor = factor;
  a.bound = value;
  a.upper = upper;
  a.reads = std::max(component, factor) + 1;
  compile();  // the steps carry the bound
}

StateSet product_at_least(int i, int k, double value, std::string name) {
  StateSet s = StateSet::atom(std::move(name), [i, k, value](const double* x) { return x[i] * x[k] - value; });
  s.mark_bound(i, value, false, k);
  return s;
}

StateSet product_at_most(int i, int k, double value, std::string name) {
  StateSet s = StateSet::atom(std::move(name), [i, k, value](const double* x) { return value - x[i] * x[k]; });
  s.mark_bound(i, value, true, k);
  return s;
}

namespace {
StateSet hybrid_time_bound(int dim, bool jump_count, bool upper, double value) {
  if (dim <= 0) throw InvalidArgument("a bound of hybrid time needs the state dimension (> 0)");
  const int component = jump_count ? dim + 1 : dim;  // the extended point (x, t, j)
  StateSet s = upper ? at_most(component, value) : at_least(component, value);
  s = s.reading_hybrid_time(dim);
  return s;
}
}  // namespace

StateSet time_at_least(int dim, double value) { return hybrid_time_bound(dim, false, false, value); }
StateSet time_at_most(int dim, double value) { return hybrid_time_bound(dim, false, true, value); }
StateSet jump_count_at_least(int dim, double value) { return hybrid_time_bound(dim, true, false, value); }
StateSet jump_count_at_most(int dim, double value) { return hybrid_time_bound(dim, true, true, value); }

StateSet equal_to(int component, double value) {
  return (at_least(component, value) && at_most(component, value)).as_thin();
}

StateSet StateSet::as_thin() const {
  StateSet s = *this;
  for (Atom& a : s.atoms_) a.thin = true;
  return s;
}

}  // namespace hybrid
