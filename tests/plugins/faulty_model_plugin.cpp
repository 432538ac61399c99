// A plugin whose code throws where and when the user says (fault
// injection for "faults contained", hybrid/model_error.hpp).
//
// test-faulty: x' = 1 on C = {x <= jump_at}, x → 0 on D = {x >= jump_at}; from
// x0 = 0 the k-th jump is at t = k jump_at. The part named by `where` throws
// (of the type named by `kind`) once t >= throw_at or x >= throw_x:
//   flow    f(x, t, j)
//   jump    G(x, t, j)
//   set     C's atom (a function of x alone: x >= throw_x only)
//   check   the initial-state check (x0 >= throw_x only)
//   certificate   V of the certificate Vfaulty (x >= throw_x only)
//   bind    the binding of Vfaulty to the model (always, before any sample)
// test-faulty-relay: τ' = 1, v' = −v − F Sign(v) (B = c = e_v, F = 0.5), for
// Moreau; with where = flow its smooth flow throws once τ >= throw_at, with
// where = distance its |x|_A = |v| (evaluated for the summary, after the
// solution) throws always.
#include <cmath>
#include <new>
#include <span>
#include <stdexcept>
#include <string>

#include "hybrid/models/plugin.hpp"

namespace {

// The values of the parameters `where` and `kind` (choice indices).
enum class Where { flow, jump, set, check, certificate, bind, distance };
enum class Kind { standard, integer, invalid_argument, bad_alloc };

const std::string kPlaceNames[] = {
    "flow map",          "jump map", "flow set", "initial-state check", "certificate", "certificate binding",
    "attractor distance"};

[[noreturn]] void raise(double kind, Where where) {
  const std::string what = "test-faulty: the " + kPlaceNames[static_cast<int>(where)] + " threw";
  switch (static_cast<Kind>(kind)) {
    case Kind::integer:
      throw 42;
    case Kind::invalid_argument:
      throw hybrid::InvalidArgument(what + " InvalidArgument");
    case Kind::bad_alloc:
      throw std::bad_alloc();
    case Kind::standard:
      break;
  }
  throw std::runtime_error(what);
}

struct Faulty {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double where = 0.0, kind = 0.0;  // Where::flow, Kind::standard
  double throw_at = 1e300, throw_x = 1e300, jump_at = 1.0;

  void fault_at(Where place, double x, double t) const {
    if (static_cast<Where>(where) == place && (t >= throw_at || x >= throw_x)) raise(kind, place);
  }
  hybrid::Vec<1> flow(const hybrid::Vec<1>& x, double t, long) const {
    fault_at(Where::flow, x[0], t);
    return hybrid::Vec<1>{1.0};
  }
  hybrid::Vec<1> jump(const hybrid::Vec<1>& x, double t, long) const {
    fault_at(Where::jump, x[0], t);
    return hybrid::Vec<1>{0.0};
  }
  hybrid::Set<1> flow_set() const {
    const Faulty m = *this;
    return hybrid::StateSet::atom(
        "x <= jump_at",
        [m](const double* x) {
          m.fault_at(Where::set, x[0], -1e300);
          return m.jump_at - x[0];
        },
        1);
  }
  hybrid::Set<1> jump_set() const { return hybrid::at_least(0, jump_at); }
  void check_initial_state(const hybrid::Vec<1>& x) const { fault_at(Where::check, x[0], -1e300); }
};

struct FaultyV {
  static constexpr int dim = 1;
  Faulty m;
  double value(const hybrid::Vec<1>& x) const {
    m.fault_at(Where::certificate, x[0], -1e300);
    return x[0] * x[0];
  }
};

struct FaultyRelay {
  static constexpr int dim = 2;
  static constexpr std::array<std::string_view, dim> components{"tau", "v"};
  double where = 0.0, kind = 0.0, throw_at = 1e300;  // where: 0 flow, 1 distance
  double throw_v = -1e300;                           // where = distance: |x|_A throws where v >= throw_v
  hybrid::Vec<2> smooth_flow(const hybrid::Vec<2>& x) const {
    if (where == 0.0 && x[0] >= throw_at) raise(kind, Where::flow);
    return hybrid::Vec<2>{1.0, -x[1]};
  }
  hybrid::Vec<2> relay_input() const { return hybrid::Vec<2>{0.0, 1.0}; }
  hybrid::Vec<2> relay_output() const { return hybrid::Vec<2>{0.0, 1.0}; }
  double relay_bound() const { return 0.5; }
  hybrid::Vec<2> jump(const hybrid::Vec<2>& x) const { return x; }
  hybrid::Set<2> flow_set() const { return hybrid::everywhere(); }
  hybrid::Set<2> jump_set() const { return hybrid::nowhere(); }
};

// test-no-successor: x' = −1 on C = {x ≥ 0}, D = {x ≥ 1} with G(x) = {}
// (set-valued, empty): a certificate's jump condition has nothing to compare.
struct NoSuccessor {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  hybrid::Vec<1> flow(const hybrid::Vec<1>&) const { return hybrid::Vec<1>{-1.0}; }
  std::vector<hybrid::Vec<1>> jump(const hybrid::Vec<1>&) const { return {}; }
  hybrid::Set<1> flow_set() const { return hybrid::at_least(0, 0.0); }
  hybrid::Set<1> jump_set() const { return hybrid::at_least(0, 1.0); }
};
struct SquareV {  // V = x²: ⟨∇V, f⟩ = −2x ≤ 0 on C
  static constexpr int dim = 1;
  double value(const hybrid::Vec<1>& x) const { return x[0] * x[0]; }
};

template <class M>
hybrid::ParamSpec<M> choice(const char* name, double M::*member, const char* what, std::vector<std::string> names) {
  return {name, [member](M& m) -> double& { return m.*member; }, what, std::move(names)};
}

const std::vector<std::string> kWhere{"flow", "jump", "set", "check", "certificate", "bind"};
const std::vector<std::string> kKinds{"std", "int", "invalid_argument", "bad_alloc"};

}  // namespace

HYBRID_PLUGIN(registrar) {
  registrar.add_model<Faulty>("test-faulty", "x' = 1, x -> 0 at x >= jump_at; throws where and when asked",
                              {choice<Faulty>("where", &Faulty::where, "the part that throws", kWhere),
                               choice<Faulty>("kind", &Faulty::kind, "what it throws", kKinds),
                               {"throw_at", &Faulty::throw_at, "throws once t >= throw_at"},
                               {"throw_x", &Faulty::throw_x, "throws once x >= throw_x"},
                               {"jump_at", &Faulty::jump_at, "D = {x >= jump_at}"}},
                              {0.0});
  registrar.add_certificate<Faulty>("Vfaulty", {"test-faulty"}, {.lo = {0.0}, .hi = {2.0}}, [](const Faulty& m) {
    if (static_cast<Where>(m.where) == Where::bind) raise(m.kind, Where::bind);
    return FaultyV{m};
  });
  registrar.add_model<NoSuccessor>("test-no-successor", "x' = -1 on x >= 0; D = {x >= 1} with no successor", {}, {2.0});
  registrar.add_certificate<NoSuccessor>("Vnosucc", {"test-no-successor"}, {.lo = {0.0}, .hi = {2.0}},
                                         [](const NoSuccessor&) { return SquareV{}; });
  registrar.add_model<FaultyRelay>(
      "test-faulty-relay", "tau' = 1, v' = -v - 0.5 Sign(v); throws once tau >= throw_at",
      {choice<FaultyRelay>("where", &FaultyRelay::where, "the part that throws", {"flow", "distance"}),
       choice<FaultyRelay>("kind", &FaultyRelay::kind, "what it throws", kKinds),
       {"throw_at", &FaultyRelay::throw_at, "throws once tau >= throw_at"},
       {"throw_v", &FaultyRelay::throw_v, "where = distance: throws where v >= throw_v"}},
      {0.0, 1.0}, FaultyRelay{}, [](const FaultyRelay& m, std::span<const double> x) {
        if (m.where == 1.0 && x[1] >= m.throw_v) raise(m.kind, Where::distance);
        return std::abs(x[1]);
      });
}
