// ranz_marshall: gas-particle convection, Eqs. 31-32 of the paper (Ranz & Marshall 1952):
//   q_pf = Nu pi d k_f (T_f - T_p),  Nu = 2 + 0.6 Re_p^1/2 Pr^1/3,  Pr = mu c_f / k_f,
// with Re_p of Eq. 28 (void fraction included, as the paper defines it).
#pragma once

#include <cmath>
#include <numbers>

namespace ember::coupling {

struct RanzMarshall {
  static double nusselt(double re, double prandtl) {
    return 2.0 + 0.6 * std::sqrt(re) * std::cbrt(prandtl);  // Eq. 32
  }
  // The conductance h A = Nu pi d k_f [W/K] of Eq. 31: q_pf = h A (T_f - T_p).
  static double conductance(double nusselt_number, double diameter, double gas_conductivity) {
    return nusselt_number * std::numbers::pi * diameter * gas_conductivity;
  }
  // Heat rate into the particle [W] (Eq. 31).
  static double heat_rate(double nusselt_number, double diameter, double gas_conductivity,
                          double gas_temperature, double particle_temperature) {
    return conductance(nusselt_number, diameter, gas_conductivity) *
           (gas_temperature - particle_temperature);
  }
};

}  // namespace ember::coupling
