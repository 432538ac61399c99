#include "hybrid/interconnection.hpp"

#include <algorithm>

namespace hybrid {

int Interconnection::add(Subsystem s) {
  if (s.state_dim <= 0) throw InvalidArgument("subsystem " + s.name + ": state_dim must be > 0");
  if (s.input_dim < 0 || s.output_dim < 0) throw InvalidArgument("subsystem " + s.name + ": negative input/output dim");
  if (!s.flow || !s.jump || (s.output_dim > 0 && !s.output)) {
    throw InvalidArgument("subsystem " + s.name + ": flow, jump and (with outputs) output are required");
  }
  if (s.state_names.empty()) {
    for (int i = 0; i < s.state_dim; ++i) s.state_names.push_back(s.name + ".x" + std::to_string(i + 1));
  }
  if (static_cast<int>(s.state_names.size()) != s.state_dim) {
    throw InvalidArgument("subsystem " + s.name + ": " + std::to_string(s.state_names.size()) +
                          " state names for state_dim " + std::to_string(s.state_dim));
  }
  offsets_.push_back(subs_.empty() ? 0 : offsets_.back() + subs_.back().state_dim);
  wires_.emplace_back(s.input_dim);
  subs_.push_back(std::move(s));
  return subsystem_count() - 1;
}

void Interconnection::check_input(int to, int input) const {
  if (to < 0 || to >= subsystem_count()) {
    throw InvalidArgument("connect: target subsystem " + std::to_string(to) + " does not exist");
  }
  if (input < 0 || input >= subs_[to].input_dim) {
    throw InvalidArgument("connect: " + subs_[to].name + " has no input " + std::to_string(input));
  }
  if (wires_[to][input].wired()) {
    throw InvalidArgument("connect: input " + std::to_string(input) + " of " + subs_[to].name + " is wired twice");
  }
}

void Interconnection::connect(int from, int output, int to, int input) {
  if (from < 0 || from >= subsystem_count()) {
    throw InvalidArgument("connect: source subsystem " + std::to_string(from) + " does not exist");
  }
  if (to < 0 || to >= subsystem_count()) {
    throw InvalidArgument("connect: target subsystem " + std::to_string(to) + " does not exist");
  }
  if (output < 0 || output >= subs_[from].output_dim) {
    throw InvalidArgument("connect: " + subs_[from].name + " has no output " + std::to_string(output));
  }
  check_input(to, input);
  wires_[to][input] = {from, output};
}

void Interconnection::connect_input(int to, int input, std::function<double(double t)> signal) {
  check_input(to, input);
  if (!signal) throw InvalidArgument("connect_input: the signal for " + subs_[to].name + " is empty");
  signals_.push_back(std::move(signal));
  wires_[to][input].signal = static_cast<int>(signals_.size()) - 1;
}

bool Interconnection::reads_hybrid_time() const {
  for (int k = 0; k < subsystem_count(); ++k) {
    if (subs_[k].flow_set.reads_hybrid_time() || subs_[k].jump_set.reads_hybrid_time()) return true;
    for (const Wire& w : wires_[k]) {
      if (w.signal >= 0) return true;
    }
  }
  return false;
}

int Interconnection::dim() const {
  int n = 0;
  for (const auto& s : subs_) n += s.state_dim + 1;
  return n;
}

int Interconnection::counter_index(int k) const {
  int n = 0;
  for (const auto& s : subs_) n += s.state_dim;
  return n + k;
}

std::vector<double> Interconnection::initial_state(const std::vector<std::vector<double>>& states) const {
  if (static_cast<int>(states.size()) != subsystem_count()) {
    throw InvalidArgument("initial_state: " + std::to_string(states.size()) + " states for " +
                          std::to_string(subsystem_count()) + " subsystems");
  }
  std::vector<double> X;
  for (int k = 0; k < subsystem_count(); ++k) {
    if (static_cast<int>(states[k].size()) != subs_[k].state_dim) {
      throw InvalidArgument("initial_state: subsystem " + subs_[k].name + " has " + std::to_string(subs_[k].state_dim) +
                            " components, got " + std::to_string(states[k].size()));
    }
    X.insert(X.end(), states[k].begin(), states[k].end());
  }
  X.resize(dim(), 0.0);  // j_k = 0
  return X;
}

void Interconnection::compute_inputs(const double* X, double t) const {
  for (int k = 0; k < subsystem_count(); ++k) {
    if (subs_[k].output_dim > 0) subs_[k].output(X + offsets_[k], y_[k].data());
  }
  for (int k = 0; k < subsystem_count(); ++k) {
    for (int i = 0; i < subs_[k].input_dim; ++i) {
      const Wire w = wires_[k][i];
      u_[k][i] = w.signal >= 0 ? signals_[w.signal](t) : y_[w.from][w.output];
    }
  }
}

void Interconnection::fill_z(int k, const double* X, double t, double* z) const {
  const Subsystem& sk = subs_[k];
  std::copy(X + offsets_[k], X + offsets_[k] + sk.state_dim, z);
  for (int i = 0; i < sk.input_dim; ++i) {
    const Wire w = wires_[k][i];
    if (w.signal >= 0) {
      z[sk.state_dim + i] = signals_[w.signal](t);
      continue;
    }
    // y_m into a local buffer, never the shared scratch (sets are evaluated
    // while a flow or jump may be using it); on the stack for the usual few
    // outputs, so guard evaluation does not allocate.
    const int p = subs_[w.from].output_dim;
    double small[32];
    std::vector<double> large;
    double* y = small;
    if (p > 32) {
      large.resize(p);
      y = large.data();
    }
    subs_[w.from].output(X + offsets_[w.from], y);
    z[sk.state_dim + i] = y[w.output];
  }
  if (sk.flow_set.reads_hybrid_time() || sk.jump_set.reads_hybrid_time()) {
    z[sk.state_dim + sk.input_dim] = t;
    z[sk.state_dim + sk.input_dim + 1] = X[counter_index(k)];  // j_k
  }
}

void Interconnection::flow(const double* X, double t, double* dX) const {
  compute_inputs(X, t);
  for (int k = 0; k < subsystem_count(); ++k) subs_[k].flow(X + offsets_[k], u_[k].data(), dX + offsets_[k]);
  std::fill(dX + counter_index(0), dX + dim(), 0.0);  // counters do not flow
}

void Interconnection::jump(const double* X, double t, std::vector<double>& successors) const {
  compute_inputs(X, t);
  const std::size_t base = successors.size();
  successors.insert(successors.end(), X, X + dim());
  double* Xp = successors.data() + base;
  for (int k = 0; k < subsystem_count(); ++k) {
    const Subsystem& s = subs_[k];
    fill_z(k, X, t, z_[k].data());
    if (!s.jump_set.contains(z_[k].data(), set_tolerance)) continue;  // keeps its state
    s.jump(X + offsets_[k], u_[k].data(), Xp + offsets_[k]);
    Xp[counter_index(k)] += 1.0;
  }
}

ErasedModel Interconnection::model() const {
  if (subs_.empty()) throw InvalidArgument("interconnection has no subsystems");
  for (int k = 0; k < subsystem_count(); ++k) {
    for (int i = 0; i < subs_[k].input_dim; ++i) {
      if (!wires_[k][i].wired()) {
        throw InvalidArgument("input " + std::to_string(i) + " of subsystem " + subs_[k].name + " is not connected");
      }
    }
  }
  y_.assign(subsystem_count(), {});
  u_.assign(subsystem_count(), {});
  z_.assign(subsystem_count(), {});
  for (int k = 0; k < subsystem_count(); ++k) {
    y_[k].assign(subs_[k].output_dim, 0.0);
    u_[k].assign(subs_[k].input_dim, 0.0);
    z_[k].assign(subs_[k].state_dim + subs_[k].input_dim + 2, 0.0);  // (x_k, u_k, t, j_k)
  }
  ErasedModel m;
  m.dim = dim();
  for (const auto& s : subs_)
    m.component_names.insert(m.component_names.end(), s.state_names.begin(), s.state_names.end());
  for (const auto& s : subs_) m.component_names.push_back("j_" + s.name);
  m.flow_set = StateSet::everything();
  m.jump_set = StateSet::nothing();
  // With hybrid time the composite's sets are evaluated at (X, t, j): t at
  // component dim() (state_set.hpp).
  const int time_at = reads_hybrid_time() ? dim() : -1;
  for (int k = 0; k < subsystem_count(); ++k) {
    const Subsystem& s = subs_[k];
    // z_k = (x_k, u_k) from the composite state; inputs through the wiring.
    auto z_of_X = std::make_shared<const StateSet::StateMap>(
        [this, k, time_at](const double* X, double* z) { fill_z(k, X, time_at >= 0 ? X[time_at] : 0.0, z); });
    const int zdim = s.state_dim + s.input_dim;
    m.flow_set = m.flow_set && s.flow_set.pulled_back(z_of_X, zdim, s.name + ": ", time_at);
    m.jump_set = m.jump_set || s.jump_set.pulled_back(z_of_X, zdim, s.name + ": ", time_at);
  }
  m.sets_read_hybrid_time = time_at >= 0;
  m.context = this;
  m.flow = [](const void* c, double t, long, const double* X, double* dX) {
    static_cast<const Interconnection*>(c)->flow(X, t, dX);
  };
  m.jump = [](const void* c, double t, long, const double* X, std::vector<double>& out) {
    static_cast<const Interconnection*>(c)->jump(X, t, out);
  };
  return m;
}

}  // namespace hybrid
