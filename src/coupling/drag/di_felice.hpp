// di_felice: the drag on a particle in a multiparticle system, Di Felice (1994), as the paper
// writes it (Eqs. 24-28):
//   F_d  = F_d0 alpha_f^-(gamma + 1)                                          (Eq. 24)
//   F_d0 = 1/2 rho_f C_D (pi d^2 / 4) alpha_f^2 |u - v| (u - v)               (Eq. 25)
//   gamma = 3.7 - 0.65 exp(-(1.5 - log10 Re_p)^2 / 2)                         (Eq. 26)
//   C_D = 24 / Re_p (Re_p <= 1), (0.63 + 4.8 / Re_p^0.5)^2 (Re_p > 1)          (Eq. 27)
//   Re_p = rho_f d alpha_f |u - v| / mu                                       (Eq. 28)
// The exponent -(gamma + 1) goes with the pressure-gradient form of the gas momentum equation
// (Eq. 19) and the buoyancy of Eq. 29 (DESIGN.md).
//
// Usage (case file, issue 4): coupling: {drag: di_felice}
// Limitations: the C_D switch at Re_p = 1 is discontinuous (as written in the paper: 24 against
// 29.3 at Re_p = 1); kept for fidelity.
#pragma once

#include <cmath>
#include <numbers>

#include "core/vec.hpp"

namespace ember::coupling {

struct DiFelice {
  // Eq. 27.
  static double drag_coefficient(double re) {
    if (re <= 1.0) return 24.0 / re;
    const double s = 0.63 + 4.8 / std::sqrt(re);
    return s * s;
  }
  // Eq. 26.
  static double exponent(double re) {
    const double l = 1.5 - std::log10(re);
    return 3.7 - 0.65 * std::exp(-0.5 * l * l);
  }
  // Force on the particle from the gas [N]: slip = u - v, alpha = the void fraction around it.
  static Vec2 force(const Vec2& slip, double alpha, double diameter, double gas_density,
                    double gas_viscosity) {
    const double speed = norm(slip);
    if (speed == 0) return {};
    const double re = gas_density * diameter * alpha * speed / gas_viscosity;  // Eq. 28
    const double f0 = 0.5 * gas_density * drag_coefficient(re) * 0.25 * std::numbers::pi *
                      diameter * diameter * alpha * alpha * speed;  // Eq. 25, over |u - v|
    return (f0 * std::pow(alpha, -(exponent(re) + 1.0))) * slip;    // Eq. 24
  }
};

}  // namespace ember::coupling
