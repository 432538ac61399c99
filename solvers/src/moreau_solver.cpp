#include "hybrid/solvers/moreau_solver.hpp"

#include <cmath>
#include <sstream>

#include "hybrid/enum_names.hpp"
#include "hybrid/errors.hpp"
#include "moreau_loop.hpp"

namespace hybrid {

namespace {

constexpr EnumName<MoreauVariant> kMoreauVariants[] = {
    {MoreauVariant::algorithm1, "algorithm1"},
    {MoreauVariant::prox, "prox"},
    {MoreauVariant::theta, "theta"},
};

}  // namespace

std::span<const EnumName<MoreauVariant>> moreau_variant_names() { return kMoreauVariants; }

std::string_view to_string(MoreauVariant v) { return name_of<MoreauVariant>(kMoreauVariants, v); }

MoreauVariant moreau_variant_from_string(std::string_view name) {
  return value_of<MoreauVariant>(kMoreauVariants, name, "Moreau variant");
}

void MoreauOptions::validate() const {
  auto bad = [](const char* field, double v, const char* req) {
    std::ostringstream os;
    os << field << " = " << v << " is invalid: " << req;
    throw InvalidArgument(os.str());
  };
  if (!(h > 0.0) || !std::isfinite(h)) bad("h", h, "must be a finite step size > 0");
  if (!(theta >= 0.5 && theta <= 1.0)) bad("theta", theta, "must be in [0.5, 1]");
  if (!(mu >= 0.0) || !std::isfinite(mu)) bad("mu", mu, "must be >= 0 (0: automatic)");
  if (!(fixed_point_tolerance > 0.0)) bad("fixed_point_tolerance", fixed_point_tolerance, "must be > 0");
  if (max_fixed_point_iterations <= 0)
    bad("max_fixed_point_iterations", static_cast<double>(max_fixed_point_iterations), "must be > 0");
  if (sample_every <= 0) bad("sample_every", static_cast<double>(sample_every), "must be >= 1");
  if (!(set_tolerance >= 0.0)) bad("set_tolerance", set_tolerance, "must be >= 0");
  if (zeno_jumps <= 0) bad("zeno_jumps", static_cast<double>(zeno_jumps), "must be > 0");
  if (!std::isfinite(setpoint)) bad("setpoint", setpoint, "must be finite");
}

MoreauResult simulate_moreau(const ErasedRelayModel& model, std::span<const double> x0, const Horizon& horizon,
                             const MoreauOptions& options) {
  options.validate();
  horizon.validate();
  if (!std::isfinite(horizon.t)) throw InvalidArgument("time-stepping needs a finite tspan end");
  const int n = model.dim;
  if (static_cast<int>(x0.size()) != n) {
    throw InvalidArgument("x0 has " + std::to_string(x0.size()) + " components but the model has dimension " +
                          std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x0[i])) {
      throw InvalidArgument("x0 component " + model.component_names[i] + " is not finite");
    }
  }
  // Fixed-size code for the dimensions of the catalogue's relay models and
  // small user models; one dynamic-size copy for the rest.
  switch (n) {
    case 1:
      return detail::run_moreau<1>(model, x0, horizon, options);
    case 2:
      return detail::run_moreau<2>(model, x0, horizon, options);
    case 3:
      return detail::run_moreau<3>(model, x0, horizon, options);
    case 4:
      return detail::run_moreau<4>(model, x0, horizon, options);
    case 5:
      return detail::run_moreau<5>(model, x0, horizon, options);
    case 6:
      return detail::run_moreau<6>(model, x0, horizon, options);
    default:
      return detail::run_moreau<Eigen::Dynamic>(model, x0, horizon, options);
  }
}

}  // namespace hybrid
