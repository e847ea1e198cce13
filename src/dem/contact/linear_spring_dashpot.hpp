// linear_spring_dashpot: the paper's three-equation contact law (Cundall & Strack 1979, with the
// rolling resistance of Iwashita & Oda 1998 in the elastic-plastic form of Ai et al. 2011).
//
//   F_n = -k_n delta_n - eta_n v_n                      (Eq. 5)
//   F_t = -k_t delta_t - eta_t v_t,  |F_t| <= f_s |F_n| (Eqs. 6, 8, 10)
//   T_r = -k_r alpha   - eta_r omega, |T_r| <= f_r |F_n| (Eqs. 7, 9, 11)
//
// Parameter choices the paper leaves open (docs/dem.md):
//   eta_n = 2 zeta sqrt(m* k_n), zeta = -ln e / sqrt(pi^2 + ln^2 e)   (log decrement; Ting &
//   Corkum) k_t   = ratio k_n (default 2/7: same period in normal and tangential for solid spheres)
//   eta_t = 2 zeta sqrt((2/7) m* k_t)   (2/7 m*: effective tangential mass of two solid spheres)
//   k_r   = 2.25 k_n f_r^2               (Ai et al. 2011, Eq. 14, with mu_r R_r = f_r)
//   eta_r = 2 zeta_r sqrt(I_r k_r)       (Ai et al. 2011, Eq. 17), switched off while the rolling
//                                         torque sits at its limit (their model C)
// The normal force is not clipped at zero: the contact ends when the overlap does, so the
// restitution coefficient is exactly e (Eq. 5 as written).
//
// Usage (case file):
//   contact:
//     model: linear_spring_dashpot
//     normal_stiffness: 1.0e4        # k_n [N/m], required
//     tangential_stiffness_ratio: 0.2857  # k_t/k_n, default 2/7
//     restitution: 0.9               # e, required
//     sliding_friction: 0.3          # f_s, required
//     rolling_friction: 5.0e-5       # f_r [m], default 0 (off)
//     rolling_damping_ratio: 0.3     # zeta_r, default 0.3
// Limitations: one material; the tangential history is lost when a particle slides from one wall
// feature (segment or vertex) to the next.
#pragma once

#include <cmath>
#include <numbers>

#include "core/vec.hpp"

namespace ember::dem {

struct LinearSpringDashpotParameters {
  double normal_stiffness = 0;  // k_n [N/m]
  double tangential_stiffness_ratio = 2.0 / 7.0;
  double restitution = 1;              // e
  double sliding_friction = 0;         // f_s
  double rolling_friction = 0;         // f_r [m]
  double rolling_damping_ratio = 0.3;  // zeta_r
};

// Per-contact state carried from step to step (Eqs. 6, 7: delta_t and alpha accumulate).
struct ContactHistory {
  Vec2 tangential_displacement{};  // delta_t, in the frame of the first body
  double rolling_angle = 0;        // alpha, first body minus second
};

// What the driver hands the law for one contact: all of it is geometry or kinematics.
struct ContactInput {
  Vec2 normal;             // unit vector from the first body towards the second
  double overlap;          // delta_n > 0
  Vec2 relative_velocity;  // velocity of the first body's contact point minus the second's
  double relative_omega;   // omega_1 - omega_2 (2D: about the plane normal)
  double effective_mass;   // m* = m1 m2 / (m1 + m2); m1 for a wall
  double rolling_inertia;  // I_r of Ai et al. 2011, Eq. 18
  double time_step;
};

// The damping coefficients of one pair of bodies: they depend on the bodies' masses and
// inertias only, so a driver may compute them once for all the pairs of one kind (a bed of one
// bead size has one kind of pair, and one of particle and wall).
struct ContactDamping {
  double normal;      // eta_n [kg/s]
  double tangential;  // eta_t [kg/s]
  double rolling;     // eta_r [kg m^2/s]
};

struct ContactOutput {
  Vec2 normal_force;      // on the first body
  Vec2 tangential_force;  // on the first body
  double rolling_torque;  // on the first body
};

class LinearSpringDashpot {
 public:
  explicit LinearSpringDashpot(const LinearSpringDashpotParameters& p)
      : kn_(p.normal_stiffness),
        kt_(p.tangential_stiffness_ratio * p.normal_stiffness),
        zeta_(damping_ratio(p.restitution)),
        fs_(p.sliding_friction),
        fr_(p.rolling_friction),
        kr_(2.25 * p.normal_stiffness * p.rolling_friction * p.rolling_friction),
        zeta_r_(p.rolling_damping_ratio),
        normal_damping_(2.0 * zeta_ * std::sqrt(kn_)),
        tangential_damping_(2.0 * zeta_ * std::sqrt((2.0 / 7.0) * kt_)) {}

  // zeta = -ln e / sqrt(pi^2 + ln^2 e): damping ratio that gives restitution e for a linear
  // spring-dashpot (the logarithmic decrement).
  static double damping_ratio(double restitution) {
    const double l = std::log(restitution);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  }
  // eta = 2 zeta sqrt(m k).
  static double damping(double zeta, double mass, double stiffness) {
    return 2.0 * zeta * std::sqrt(mass * stiffness);
  }
  // Damped half period: pi / sqrt(k/m* - (eta/2m*)^2), the duration of a head-on contact.
  static double contact_duration(double stiffness, double eta, double mass) {
    const double g = eta / (2.0 * mass);
    return std::numbers::pi / std::sqrt(stiffness / mass - g * g);
  }

  [[nodiscard]] double normal_stiffness() const { return kn_; }
  [[nodiscard]] double tangential_stiffness() const { return kt_; }
  [[nodiscard]] double rolling_stiffness() const { return kr_; }
  [[nodiscard]] double damping_ratio() const { return zeta_; }
  [[nodiscard]] bool has_rolling_friction() const { return fr_ > 0; }

  // The damping coefficients for in.effective_mass and in.rolling_inertia.
  [[nodiscard]] ContactDamping damping(const ContactInput& in) const {
    // eta = 2 zeta sqrt(m k) for both springs: one sqrt(m*) serves the two.
    const double sqrt_m = std::sqrt(in.effective_mass);
    return {normal_damping_ * sqrt_m, tangential_damping_ * sqrt_m,
            kr_ > 0 ? damping(zeta_r_, in.rolling_inertia, kr_) : 0.0};
  }

  // One contact: updates the history and returns the loads on the first body.
  [[gnu::always_inline]] inline ContactOutput operator()(const ContactInput& in,
                                                         ContactHistory& h) const {
    return (*this)(in, damping(in), h);
  }
  // The same with the pair's damping given (damping(in) of an equal pair).
  // Written for the hot loop: no square root in the common (sticking, elastic-rolling-free)
  // path besides those of the geometry, squared norms compared where a norm is not needed.
  [[gnu::always_inline]] inline ContactOutput operator()(const ContactInput& in,
                                                         const ContactDamping& eta,
                                                         ContactHistory& h) const {
    const Vec2 n = in.normal;
    const double vn = dot(in.relative_velocity, n);
    const Vec2 vt = in.relative_velocity - vn * n;

    // Eq. 5: overlap pushes the first body away from the second (along -n).
    const double fn_magnitude = kn_ * in.overlap + eta.normal * vn;  // >0 repulsive
    ContactOutput out;
    out.normal_force = -fn_magnitude * n;
    const double fn_abs = std::abs(fn_magnitude);

    // Eq. 6: the tangential spring stretches with the sliding velocity; the old stretch is
    // projected onto the current tangent plane first (as LAMMPS's gran/hooke/history: the
    // normal rotates by a tiny angle per step, so the length it loses is of second order).
    Vec2 delta_t = h.tangential_displacement;
    delta_t -= dot(delta_t, n) * n;
    delta_t += in.time_step * vt;
    const double eta_t = eta.tangential;
    Vec2 ft = -kt_ * delta_t - eta_t * vt;
    // Eqs. 8, 10: Coulomb limit. The spring is reset to the stretch that the sliding force
    // implies, so that sliding stops smoothly when the drive goes away.
    const double ft2 = dot(ft, ft);
    const double ft_max = fs_ * fn_abs;
    if (ft2 > ft_max * ft_max) {
      ft *= ft_max / std::sqrt(ft2);
      delta_t = (-1.0 / kt_) * (ft + eta_t * vt);
    }
    h.tangential_displacement = delta_t;
    out.tangential_force = ft;

    // Eqs. 7, 9, 11: elastic-plastic rolling spring with damping while elastic.
    out.rolling_torque = 0;
    if (kr_ > 0) {
      double alpha = h.rolling_angle + in.time_step * in.relative_omega;
      double torque = -kr_ * alpha;
      const double torque_max = fr_ * fn_abs;
      if (std::abs(torque) > torque_max) {
        torque = std::copysign(torque_max, torque);
        alpha = -torque / kr_;
      } else {
        torque -= eta.rolling * in.relative_omega;
      }
      h.rolling_angle = alpha;
      out.rolling_torque = torque;
    }
    return out;
  }

 private:
  double kn_, kt_, zeta_, fs_, fr_, kr_, zeta_r_;
  double normal_damping_;      // 2 zeta sqrt(k_n): eta_n = normal_damping_ sqrt(m*)
  double tangential_damping_;  // 2 zeta sqrt(2/7 k_t): eta_t = tangential_damping_ sqrt(m*)
};

}  // namespace ember::dem
