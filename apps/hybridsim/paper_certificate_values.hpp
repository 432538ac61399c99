#pragma once
// The paper's Lyapunov functions with the parameters of Table 1, as
// functions of a sample of a solution (for derived arcs, decay fits and the
// along-solution checks of `hybridsim paper`).
#include <span>

namespace hybridsim::paper {

double V25(std::span<const double> x);           // (25) on (σ, φ, v) of (17), (30)
double V27(std::span<const double> x);           // (27) on (σ, φ, v, q, τ) of (23)
double V35(std::span<const double> x);           // (35) on (σ, φ̂, v, q, τ, a) of (33)
double V37(std::span<const double> x);           // (37) on (σ, φ, v, q, τ) of (23)+(36)
double V47(std::span<const double> x);           // (47) on (σ, φ, v, b, q, τ) of (44)
double Vinf_of_loop(std::span<const double> x);  // (37) on (σ, φ, v) of (38), q = sign v, τ = 0
double V27_of_44(std::span<const double> x);     // (27) on the subcomponent (σ, φ, v, q, τ) of (44)

// ∇V of the piece of V at x (V (25) at v = 0: the stick branch's), for the
// along-solution allowances of Moreau data; the components V does not read
// (τ of (30)) get 0.
void V25_gradient(std::span<const double> x, std::span<double> g);
void Vinf_of_loop_gradient(std::span<const double> x, std::span<double> g);

}  // namespace hybridsim::paper
