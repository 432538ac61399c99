#pragma once
// `hybridsim check MODEL --lyapunov NAME --prove [--prove-boxes N]`: the
// flow and jump conditions decided on all of C ∩ box and D ∩ box from the
// model's declared piecewise-affine data and V's quadratic pieces
// (verification/certificate_proof.hpp), after the declaration is compared
// with the model and V on --samples samples of C and D (a disagreement is
// refused, exit 2). JSON `verdict`: proved (exit 0), fails with a
// counterexample (exit 1), undecided with the cells left and their volume
// (exit 3). --tolerance is absolute here, in V's units (per unit time for
// the flow condition).
#include <functional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "hybrid/models/plugin.hpp"
#include "hybrid/runnable_model.hpp"
#include "hybrid/verification/certificate_proof.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybridsim/check_command.hpp"

namespace hybridsim {

struct ProveSetting {
  const hybrid::plugin::CertificateEntry& entry;
  const hybrid::verification::Certificate& V;
  hybrid::verification::Box box;
  // The sampler's projection for a set (the sampled check's).
  std::function<hybrid::verification::Projector(const hybrid::StateSet&)> projection;
  hybrid::verification::ProofRate rate;
  // The sampled check's rate has no quadratic form: --prove refuses.
  bool rate_undeclared = false;
  hybrid::verification::FlowCheckOptions flow_options;  // the sampled check's, absolute
  nlohmann::json rate_text;
};

int prove_check_report(const CheckArguments& a, const hybrid::RunnableModel& model, const ProveSetting& s,
                       std::ostream& out);

// What one proof is about, for `check --prove` and `certify`: the model's
// declared data, V's pieces and V as a function (the sampled check's, for
// the comparison of the declaration and the confirmation of a
// counterexample), on the box.
struct ProofSubject {
  const hybrid::RunnableModel& model;
  const hybrid::PiecewiseAffine& data;
  const hybrid::PiecewiseQuadratic& pieces;
  const hybrid::verification::Certificate& V;
  hybrid::verification::ProofRate rate;
  hybrid::verification::Box box;
  std::function<hybrid::verification::Projector(const hybrid::StateSet&)> projection;
  hybrid::verification::FlowCheckOptions flow_options;
};

// The declaration checked on a.samples samples of C and D (a disagreement
// is refused: InvalidArgument), then both conditions proved with
// a.tolerance and a.prove_boxes. JSON fields declaration_check, flow, jump,
// verdict ("proved", "fails", "undecided"); `status` 0, 1, 3.
nlohmann::json prove_subject(const CheckArguments& a, const ProofSubject& s, int& status);

}  // namespace hybridsim
