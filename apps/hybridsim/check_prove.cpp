#include "hybridsim/check_prove.hpp"

#include <cmath>
#include <optional>

#include "hybrid/errors.hpp"
#include "hybridsim/json_text.hpp"

namespace hybridsim {

namespace {

using namespace hybrid;
using namespace hybrid::verification;
using Verdict = RegionProofResult::Verdict;

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::proved:
      return "proved";
    case Verdict::fails:
      return "fails";
    case Verdict::undecided:
      return "undecided";
  }
  return "undecided";
}

nlohmann::json condition_json(const ConditionProof& p, const char* piece_key) {
  nlohmann::json j;
  j["verdict"] = verdict_name(p.verdict);
  j["regions"] = p.regions;
  j["empty_regions"] = p.empty_regions;
  j["boxes"] = p.boxes;
  j["undecided_boxes"] = p.undecided_boxes;
  j["undecided_volume"] = p.undecided_volume;
  if (p.verdict == Verdict::fails) {
    const RegionProof& r = p.proofs.back();
    nlohmann::json c;
    c["state"] = r.result.counterexample;
    c[piece_key] = r.piece;
    c[r.after.empty() ? "V_piece" : "V_piece_before"] = r.before;
    if (!r.after.empty()) c["V_piece_after"] = r.after;
    c["value"] = {r.result.value.lo, r.result.value.hi};  // rigorous bounds of the declared condition
    c["checked_value"] = p.checked_value;                 // the model's own code, floating point
    j["counterexample"] = c;
  }
  nlohmann::json left = nlohmann::json::array();
  for (const RegionProof& r : p.proofs) {
    if (r.result.undecided_boxes == 0 || left.size() >= 8) continue;
    nlohmann::json u;
    u[piece_key] = r.piece;
    u[r.after.empty() ? "V_piece" : "V_piece_before"] = r.before;
    if (!r.after.empty()) u["V_piece_after"] = r.after;
    u["boxes"] = r.result.undecided_boxes;
    u["volume"] = r.result.undecided_volume;
    u["fraction"] = r.result.volume > 0.0 ? r.result.undecided_volume / r.result.volume : 1.0;
    nlohmann::json ex = nlohmann::json::array();
    for (const auto& [lo, hi] : r.result.undecided_examples) ex.push_back({{"lo", lo}, {"hi", hi}});
    u["examples"] = ex;
    left.push_back(u);
  }
  if (!left.empty()) j["undecided"] = left;
  return j;
}

// The model's sets and violation functions, relay or not. The violations
// are the sampled check's (absolute: the declaration is compared term by
// term).
struct ModelConditions {
  StateSet flow_set, jump_set;
  ViolationFunction flow, jump;
};

}  // namespace

nlohmann::json prove_subject(const CheckArguments& a, const ProofSubject& s, int& status) {
  validate_declaration(s.data, s.pieces);
  const JumpCheckOptions jo{.tolerance = a.tolerance, .relative = false};
  ModelConditions m;
  std::optional<ErasedRelayModel> relay = s.model.relay();
  std::optional<ErasedModel> erased;
  if (relay) {
    m = {relay->flow_set, relay->jump_set, flow_violation_function(*relay, s.V, s.flow_options),
         jump_violation_function(*relay, s.V, jo)};
  } else {
    erased = s.model.erased();
    m = {erased->flow_set, erased->jump_set, flow_violation_function(*erased, s.V, s.flow_options),
         jump_violation_function(*erased, s.V, jo)};
  }
  const bool has_jumps = !m.jump_set.is_nothing();

  // The declaration against the model, on the sampled check's samples.
  const SamplerOptions so{.count = a.samples, .seed = a.seed, .membership_tolerance = 0.0, .allow_fewer = true};
  const SamplerOptions jump_so{.count = a.samples, .seed = a.seed + 1, .allow_fewer = true};
  const std::string who = "--prove: the declared piecewise-affine data disagree with model " + s.model.name() +
                          " or certificate " + s.V.name + ": ";
  const DeclarationCheck flow_decl = check_flow_declaration(
      s.data, s.pieces, s.rate, s.V.V, sample_in_set(m.flow_set, s.box, so, s.projection(m.flow_set)), m.flow);
  if (!flow_decl.problem.empty()) throw InvalidArgument(who + flow_decl.problem);
  DeclarationCheck jump_decl;
  if (has_jumps) {
    jump_decl = check_jump_declaration(s.data, s.pieces, s.V.V,
                                       sample_in_set(m.jump_set, s.box, jump_so, s.projection(m.jump_set)), m.jump);
    if (!jump_decl.problem.empty()) throw InvalidArgument(who + jump_decl.problem);
  }

  const RegionProofOptions ro{.tolerance = a.tolerance, .max_boxes = a.prove_boxes};
  const auto confirm_in = [&](const StateSet& set, const ViolationFunction& violation) -> Confirmation {
    return [&set, &violation, tol = a.tolerance](std::span<const double> x, double& value) {
      if (!set.contains(x.data(), 0.0)) return false;
      value = violation(x);
      return value > tol;
    };
  };
  const ConditionProof flow = prove_flow_condition(s.data, s.pieces, s.rate, s.box, confirm_in(m.flow_set, m.flow), ro);
  std::optional<ConditionProof> jump;
  if (has_jumps) jump = prove_jump_condition(s.data, s.pieces, s.box, confirm_in(m.jump_set, m.jump), ro);

  const bool fails = flow.verdict == Verdict::fails || (jump && jump->verdict == Verdict::fails);
  const bool proved = flow.verdict == Verdict::proved && (!jump || jump->verdict == Verdict::proved);
  nlohmann::json j;
  j["tolerance"] = a.tolerance;
  j["box"] = {{"lo", s.box.lo}, {"hi", s.box.hi}};
  j["declaration_check"] = {{"flow_samples", flow_decl.samples},
                            {"jump_samples", jump_decl.samples},
                            {"worst_mismatch", std::max(flow_decl.worst_mismatch, jump_decl.worst_mismatch)}};
  j["flow"] = condition_json(flow, "flow_piece");
  j["jump"] = jump ? condition_json(*jump, "jump_piece") : nlohmann::json(nullptr);
  j["verdict"] = fails ? "fails" : proved ? "proved" : "undecided";
  status = fails ? 1 : proved ? 0 : 3;
  return j;
}

int prove_check_report(const CheckArguments& a, const RunnableModel& model, const ProveSetting& s, std::ostream& out) {
  const std::optional<PiecewiseAffine> data = model.piecewise_affine();
  if (!data) {
    throw InvalidArgument("--prove: model " + model.name() +
                          " declares no piecewise-affine structure (docs/user_guide.md, \"Proofs on whole regions\")");
  }
  const plugin::CertificateFunctions f = s.entry.bind(model);
  if (!f.pieces) {
    throw InvalidArgument("--prove: certificate " + s.entry.name +
                          " declares no quadratic pieces (docs/user_guide.md, \"Proofs on whole regions\")");
  }
  if (s.rate_undeclared) {
    throw InvalidArgument("--prove: the rate of certificate " + s.entry.name +
                          " is not declared as a quadratic form (rate_form)");
  }
  PiecewiseQuadratic pieces = f.pieces();
  if (pieces.dim < model.dim() && s.entry.leading_components) pieces = on_leading_components(pieces, model.dim());
  int status = 3;
  const nlohmann::json proof =
      prove_subject(a, {model, *data, pieces, s.V, s.rate, s.box, s.projection, s.flow_options}, status);
  nlohmann::json j;
  j["model"] = model.name();
  j["lyapunov"] = a.lyapunov;
  j["mode"] = "prove";
  j["rate"] = s.rate_text;
  j.update(proof);
  out << json_text(j) << "\n";
  return status;
}

}  // namespace hybridsim
