#pragma once
// Interconnections of hybrid subsystems with inputs and outputs.
//
// Subsystem k:  x_k' = f_k(x_k, u_k)  on C_k,   x_k⁺ = g_k(x_k, u_k)  on D_k,
//               y_k = h_k(x_k)   (outputs do not depend on inputs: no
//               algebraic loops), C_k and D_k are sets over z_k = (x_k, u_k).
// The user wires inputs to outputs, u_k[i] = y_m[o], or to exogenous
// signals of time, u_k[i] = w(t) (connect_input). Every input is wired.
//
// Hybrid time: the composite's sets read it (ErasedModel::sets_read_hybrid_time)
// when an input is exogenous (then z_k holds w(t)) or a subsystem's set
// reads hybrid time; a subsystem's set of hybrid time sees (x_k, u_k, t, j_k),
// its own jump count j_k.
//
// The composite, on X = (x_1, ..., x_N, j_1, ..., j_N):
//   C = ∩_k C_k        every subsystem can flow
//   D = ∪_k D_k        some subsystem must jump
//   G(X): the subsystems with z_k ∈ D_k jump (with inputs computed from the
//         state before the jump), the others keep their state; j_k counts
//         the jumps of subsystem k (its own hybrid time), the engine's j
//         counts the composite jumps.
// The composite is an ErasedModel, so it simulates like any model; there is
// no limit on the number of subsystems.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hybrid/erased_model.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/vec.hpp"

namespace hybrid {

struct Subsystem {
  std::string name;
  int state_dim = 0;
  int input_dim = 0;
  int output_dim = 0;
  std::vector<std::string> state_names;  // empty: <name>.x1, ...
  std::function<void(const double* x, const double* u, double* dxdt)> flow;
  std::function<void(const double* x, const double* u, double* x_plus)> jump;
  std::function<void(const double* x, double* y)> output;
  StateSet flow_set;  // over z = (x, u)
  StateSet jump_set;  // over z = (x, u)
};

// A typed subsystem: a struct with
//   static constexpr int dim, inputs, outputs;
//   Vec<dim> flow(const Vec<dim>& x, const Vec<inputs>& u) const;
//   Vec<dim> jump(const Vec<dim>& x, const Vec<inputs>& u) const;
//   Vec<outputs> output(const Vec<dim>& x) const;
//   StateSet flow_set() const, jump_set() const;   over Vec<dim + inputs>
// and optionally `components` names.
template <class S>
Subsystem make_subsystem(std::string name, const S& s) {
  constexpr int n = S::dim, m = S::inputs, p = S::outputs;
  static_assert(n > 0 && m >= 0 && p >= 0, "a subsystem needs dim > 0 and inputs, outputs >= 0");
  using U = Eigen::Matrix<double, m, 1>;
  Subsystem out;
  out.name = std::move(name);
  out.state_dim = n;
  out.input_dim = m;
  out.output_dim = p;
  if constexpr (requires { S::components; }) {
    for (const auto& c : S::components) out.state_names.emplace_back(c);
  }
  out.flow = [s](const double* x, const double* u, double* dx) {
    Eigen::Map<Vec<n>> d(dx);
    d = s.flow(Eigen::Map<const Vec<n>>(x), S::inputs > 0 ? U(Eigen::Map<const U>(u)) : U());
  };
  out.jump = [s](const double* x, const double* u, double* xp) {
    Eigen::Map<Vec<n>> d(xp);
    d = s.jump(Eigen::Map<const Vec<n>>(x), S::inputs > 0 ? U(Eigen::Map<const U>(u)) : U());
  };
  out.output = [s](const double* x, double* y) {
    if constexpr (p > 0) {
      Eigen::Map<Eigen::Matrix<double, p, 1>> d(y);
      d = s.output(Eigen::Map<const Vec<n>>(x));
    }
  };
  out.flow_set = s.flow_set();
  out.jump_set = s.jump_set();
  return out;
}

class Interconnection {
 public:
  // Returns the subsystem's index.
  int add(Subsystem s);
  // u_to[input] = y_from[output]. Throws InvalidArgument for an index out of
  // range or an input wired twice.
  void connect(int from, int output, int to, int input);
  // u_to[input] = signal(t), an exogenous input (used in flows, jumps and
  // sets alike). Throws InvalidArgument for an index out of range, an empty
  // signal or an input wired twice.
  void connect_input(int to, int input, std::function<double(double t)> signal);
  // Membership tolerance used to decide which subsystems jump (keep it equal
  // to SimulationOptions::set_tolerance).
  double set_tolerance = 1e-9;

  int subsystem_count() const { return static_cast<int>(subs_.size()); }
  int dim() const;  // Σ state_dim + one jump counter per subsystem
  int offset(int subsystem) const { return offsets_.at(subsystem); }
  // Index of subsystem k's jump counter j_k in the composite state.
  int counter_index(int subsystem) const;
  // The composite initial state: the subsystems' states, counters at 0.
  std::vector<double> initial_state(const std::vector<std::vector<double>>& states) const;
  // The composite model; it refers to this object, which must outlive it
  // and not change. Throws InvalidArgument when an input is not wired.
  // Not thread-safe: one simulation of a given Interconnection at a time.
  ErasedModel model() const;

 private:
  struct Wire {
    int from = -1, output = -1;
    int signal = -1;  // ≥ 0: an exogenous input, signals_[signal](t)
    bool wired() const { return from >= 0 || signal >= 0; }
  };
  void check_input(int to, int input) const;             // exists, not yet wired
  bool reads_hybrid_time() const;                        // an exogenous input, or a subsystem's set of (t, j)
  void compute_inputs(const double* X, double t) const;  // fills u_
  // z_k = (x_k, u_k), then (t, j_k) when k's own sets read hybrid time.
  void fill_z(int k, const double* X, double t, double* z) const;
  void flow(const double* X, double t, double* dX) const;
  void jump(const double* X, double t, std::vector<double>& successors) const;

  std::vector<Subsystem> subs_;
  std::vector<int> offsets_;
  std::vector<std::vector<Wire>> wires_;                // per subsystem, per input
  std::vector<std::function<double(double)>> signals_;  // the exogenous inputs
  mutable std::vector<std::vector<double>> y_, u_, z_;  // scratch, sized once in model()
};

}  // namespace hybrid
