#include "hybridsim/certify_command.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "hybrid/errors.hpp"
#include "hybrid/model_error.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/verification/certificate_proof.hpp"
#include "hybrid/verification/certificate_synthesis.hpp"
#include "hybrid/verification/state_samplers.hpp"
#include "hybridsim/check_command.hpp"
#include "hybridsim/check_prove.hpp"
#include "hybridsim/cli_values.hpp"
#include "hybridsim/csdp_solver.hpp"
#include "hybridsim/json_text.hpp"
#include "hybridsim/run_option_schema.hpp"
#include "hybridsim/strict_options.hpp"

namespace hybridsim {

namespace {

using namespace hybrid;
using namespace hybrid::verification;

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<std::size_t>(m.cols()));
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[static_cast<std::size_t>(c)] = m(r, c);
    rows.push_back(row);
  }
  return rows;
}

// The sampler's projection for the model's sets: the discrete components
// (those the partition fixes by equalities) drawn from the values it fixes
// them to, then the thin parts the sets' formulas show.
std::function<Projector(const StateSet&)> search_projection(const CertificateSearch& s, const Box& box) {
  std::map<int, std::vector<double>> values;
  for (const auto& [name, region] : s.partition) {
    for (const auto& c : region.constraints) {
      if (c.kind != LinearConstraint::Kind::equal) continue;
      int idx = -1, nonzero = 0;
      for (std::size_t i = 0; i < c.a.size(); ++i) {
        if (c.a[i] != 0.0) idx = static_cast<int>(i), ++nonzero;
      }
      if (nonzero != 1) continue;
      auto& v = values[idx];
      const double value = c.beta / c.a[idx];
      if (std::find(v.begin(), v.end(), value) == v.end()) v.push_back(value);
    }
  }
  std::vector<Projector> choose_modes;
  std::vector<int> discrete;
  for (const auto& [i, v] : values) {
    choose_modes.push_back(choose(i, v));
    discrete.push_back(i);
  }
  const Projector modes = all_of(choose_modes);
  return [modes, discrete, box](const StateSet& set) { return all_of({modes, thin_parts_of(set, box, discrete)}); };
}

// t of the relaxed problem below which what it found is taken to the
// proof: near the solver's accuracy (its tolerances are 1e-9, relative),
// and small enough that t |ŷ|² (|ŷ|² ≤ 28 on the paper's box) stays under
// the proof's default tolerance 1e-6.
constexpr double kFoundRelaxation = 1e-8;
// The prices of t tried in turn (Σ trace Z is of order 0.01 to 10 on the
// paper's models).
constexpr double kRelaxationPrices[] = {1e4, 1e6, 1e8};
// t above which the family is taken to hold no certificate, and the exact
// problem is asked to prove it.
constexpr double kClearlyInfeasible = 1e-4;

CertificateFamily family_of(const std::string& name) {
  if (name == "quadratic") return CertificateFamily::quadratic;
  if (name == "piecewise-quadratic") return CertificateFamily::piecewise_quadratic;
  throw InvalidArgument("--family " + name + ": must be quadratic or piecewise-quadratic");
}

}  // namespace

CLI::App* add_certify_command(CLI::App& app, CertifyArguments& a) {
  auto* c = app.add_subcommand("certify",
                               "search a Lyapunov certificate by semidefinite programming (CSDP) for a model with "
                               "declared piecewise-affine data, and prove what it finds");
  c->add_option("model", a.model, "model name")->required();
  c->add_option("--param", a.params, "NAME=VALUE (repeatable)");
  c->add_option("--family", a.family,
                "quadratic (one per mode) or piecewise-quadratic (default: per mode, with "
                "hinges at the partition's breakpoints)")
      ->check(CLI::IsMember({"quadratic", "piecewise-quadratic"}));
  add_nonnegative_option(*c, "--tolerance", a.tolerance,
                         "absolute tolerance >= 0 of the proof of what was found, finite (default 1e-6: the SDP's "
                         "accuracy)");
  add_value_option(*c, "--samples", a.samples,
                   "samples per set comparing the declaration with the model (default 2e4)");
  add_value_option(*c, "--seed", a.seed, "sampler seed");
  add_value_option(*c, "--prove-boxes", a.prove_boxes, "cells examined per region of the proof (default 400000)");
  return c;
}

int run_certify(const CertifyArguments& a, std::ostream& out) {
  if (a.samples <= 0) throw InvalidArgument("--samples must be > 0");
  if (a.prove_boxes <= 0) throw InvalidArgument("--prove-boxes must be > 0");
  const CertificateFamily family = family_of(a.family);
  const std::string model_name = models::canonical_model_name(a.model);
  auto model = models::make_model(model_name);
  model->set_parameters(parameter_assignments(a.params, "--param"));
  const std::optional<PiecewiseAffine> data = model->piecewise_affine();
  if (!data) {
    throw InvalidArgument("certify: model " + model_name +
                          " declares no piecewise-affine structure (docs/user_guide.md, \"Certificates found by "
                          "semidefinite programming\")");
  }
  if (!data->search) {
    throw InvalidArgument("certify: model " + model_name + " declares no certificate search (CertificateSearch)");
  }
  // The relaxed problem first (it has an interior: certificate_synthesis.hpp),
  // its price raised while t is above the solver's accuracy (and the solver
  // still succeeds: the best t so far is kept). What it found with t at
  // most kClearlyInfeasible goes to the proof, which decides: found or
  // undecided. A t clearly positive (the hunting loop's 3e-3) means no
  // certificate of the family, and the exact problem is solved for CSDP's
  // proof of that.
  CertificateSdp sdp;
  SdpSolution sol;
  double relaxation = NAN, price = 0.0;
  for (const double p : kRelaxationPrices) {
    CertificateSdp trial = certificate_sdp(*data, family, p);
    SdpSolution s = solve_with_csdp(trial.sdp);
    if (s.status != SdpSolution::Status::solved) break;
    const double t = s.y[static_cast<std::size_t>(trial.relaxation_variable - 1)];
    if (std::isfinite(relaxation) && !(t < relaxation)) break;  // no better than the last price
    sdp = std::move(trial);
    sol = std::move(s);
    relaxation = t;
    price = p;
    if (t <= kFoundRelaxation || t > kClearlyInfeasible) break;
  }
  if (!(relaxation <= kClearlyInfeasible)) {
    sdp = certificate_sdp(*data, family);
    sol = solve_with_csdp(sdp.sdp);
  }
  nlohmann::json j;
  j["model"] = model->name();
  j["family"] = a.family;
  j["sdp"] = {{"solver", "csdp"},
              {"variables", sdp.sdp.variables},
              {"blocks", sdp.sdp.blocks.size()},
              {"modes", sdp.modes},
              {"breakpoints", sdp.breakpoints},
              {"flow_conditions", sdp.flow_conditions},
              {"jump_conditions", sdp.jump_conditions},
              {"positivity_conditions", sdp.positivity_conditions},
              {"attractor_conditions", sdp.attractor_conditions},
              {"csdp_status", sol.code},
              {"relaxed", sdp.relaxation_variable != 0}};
  if (sdp.relaxation_variable != 0) j["sdp"]["relaxation_price"] = price;
  if (std::isfinite(relaxation)) j["sdp"]["relaxation"] = relaxation;
  if (!sol.message.empty()) j["sdp"]["message"] = sol.message;
  int status = 3;
  if (sol.status == SdpSolution::Status::infeasible) {
    j["sdp"]["farkas_residual"] = sol.farkas_residual;
    j["sdp"]["farkas_least_eigenvalue"] = sol.farkas_least_eigenvalue;
    j["verdict"] = "infeasible";
    status = 1;
  } else if (sol.status == SdpSolution::Status::failed) {
    j["verdict"] = "undecided";
  } else {
    const PiecewiseQuadratic pieces = certificate_from_solution(sdp, sol.y);
    nlohmann::json cert = nlohmann::json::array();
    for (const auto& p : pieces.pieces) {
      const std::vector<double> h(p.form.h.data(), p.form.h.data() + p.form.h.size());
      cert.push_back({{"region", p.name}, {"H", matrix_json(p.form.H)}, {"h", h}, {"h0", p.form.h0}});
    }
    j["certificate"] = cert;
    const Certificate V = certificate_of_pieces(pieces, "found by certify");
    const CertificateSearch& search = *data->search;
    const Box box{search.lo, search.hi};
    FlowCheckOptions fo;
    fo.tolerance = a.tolerance;
    const QuadraticForm decay = search.decay;
    fo.rate = [decay](std::span<const double> x) { return decay(x); };
    CheckArguments ca;
    ca.tolerance = a.tolerance;
    ca.samples = a.samples;
    ca.seed = a.seed;
    ca.prove_boxes = a.prove_boxes;
    int proof_status = 3;
    nlohmann::json proof;
    try {
      proof = prove_subject(ca, {*model, *data, pieces, V, ProofRate{decay}, box, search_projection(search, box), fo},
                            proof_status);
    } catch (const InvalidArgument&) {
      throw;
    } catch (...) {  // the model's own code (a plugin's) threw while it was compared or confirmed
      throw InvalidArgument("certify: the code of model " + model_name + " threw: " + current_exception_message());
    }
    j["proof"] = proof;
    j["proved"] = proof_status == 0;
    j["verdict"] = proof_status == 0 ? "found" : "undecided";
    status = proof_status == 0 ? 0 : 3;
  }
  out << json_text(j) << "\n";
  return status;
}

}  // namespace hybridsim
