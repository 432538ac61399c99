// The bouncing ball, the scalar corner cases of hybrid inclusions and the
// sample-and-hold loop (bouncing_ball.hpp, elementary_systems.hpp,
// sample_and_hold.hpp) in the catalogue. Names are
// kebab-case; the snake_case spellings of before stay as aliases.
#include "builtin_models.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/models/sample_and_hold.hpp"

namespace hybrid::models::builtin {

void register_elementary_models(plugin::Registrar& r) {
  r.add_model<BouncingBall>("bouncing-ball",
                            "ball on a floor: C = {h >= 0}, D = {h <= 0, v <= 0}, g = (0, -restitution v)",
                            {{"gravity", &BouncingBall::gravity, "gravitational acceleration (> 0)"},
                             {"restitution", &BouncingBall::restitution, "coefficient of restitution in [0, 1)"}},
                            {1.0, 0.0})
      .with_alias("bouncing_ball")
      .with_description(
          "flow: height' = velocity, velocity' = -gravity on C = {height >= 0}\n"
          "jump: velocity+ = -restitution velocity on D = {height <= 0, velocity <= 0}\n"
          "impacts accumulate at the Zeno time (closed form: t1 = sqrt(2 h0 / gravity), then a geometric series)\n");
  r.add_model<ResetOnEverything>("reset-everywhere", "C = D = R, f = 0, g = 0 (priority corner case)", {}, {1.0})
      .with_alias("reset_everywhere")
      .with_description(
          "C = D = R, flow x' = 0, jump x+ = 0: only the priority rule decides (jump: Zeno; flow: no jump)\n");
  r.add_model<RampWithReset>("ramp-reset", "C = {x <= ceiling}, D = R, f = 1, g = 0",
                             {{"ceiling", &RampWithReset::ceiling, "upper end of the flow set"}}, {0.0})
      .with_alias("ramp_reset")
      .with_description(
          "flow x' = 1 on C = {x <= ceiling}; jump x+ = 0 on D = R (with jump priority every point jumps)\n");
  r.add_model<EmptySets>("empty-sets", "C = D = empty: a one-point solution", {}, {0.0})
      .with_alias("empty_sets")
      .with_description("C = D = empty: the solution is the single point x0 (left_C_and_D)\n");
  r.add_model<SignFlip>("sign-flip", "only jumps: C = empty, D = R, g(x) = -x", {}, {1.0})
      .with_alias("sign_flip")
      .with_description("C = empty, D = R, jump x+ = -x: purely discrete, bounded by JSPAN\n");
  r.add_model<ConstantFlow>("constant-flow", "only flows: C = R, D = empty, f = rate",
                            {{"rate", &ConstantFlow::rate, "constant flow rate"}}, {0.0})
      .with_alias("constant_flow")
      .with_description("C = R, D = empty, flow x' = rate: purely continuous\n");
  r.add_model<BranchingReset>("branching-reset", "set-valued G: C = {x <= 1}, D = {x = 1}, G(x) = {0, far}",
                              {{"far", &BranchingReset::far, "second successor (> 1 ends the branch)"}}, {0.0})
      .with_alias("branching_reset")
      .with_description(
          "flow x' = 1 on C = {x <= 1}; on D = {x = 1} the jump map is set-valued, G(x) = {0, far};\n"
          "far > 1 lies outside C and D and ends that branch (hybridsim run --explore lists every solution)\n");
  r.add_model<QuadraticBlowup>("quadratic-blowup", "x' = x^2: finite escape time 1/x0", {}, {1.0})
      .with_alias("quadratic_blowup")
      .with_description(
          "flow x' = x^2 on C = R: finite escape time 1/x0 (the run must stop with a failure, not hang)\n");
  r.add_model<SampleAndHoldLoop>("sample-and-hold", "sample-and-hold feedback: z' = a z + u, u+ = -k z every period",
                                 {{"a", &SampleAndHoldLoop::a, "plant pole"},
                                  {"k", &SampleAndHoldLoop::k, "feedback gain"},
                                  {"period", &SampleAndHoldLoop::period, "sampling period T (> 0)"}},
                                 {1.0, 0.0, 0.0})
      .with_description(
          "flow: z' = a z + u, u' = 0, tau' = 1 on C = {tau <= period}\n"
          "jump: u+ = -k z, tau+ = 0 on D = {tau >= period} (a zero-order hold of the control law)\n"
          "samples in closed form: z_{k+1} = e^{aT} z_k + (e^{aT} - 1) u_k / a, u_{k+1} = -k z_{k+1}\n");
}

}  // namespace hybrid::models::builtin
