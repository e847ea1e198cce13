// The particles, as a structure of arrays: one contiguous array per quantity, so that the
// contact and integration loops stream through memory and vectorise.
//
// Dim is the dimension of the motion (2: spheres moving in a plane, rotating about its normal).
// Rotation quantities have Rot<Dim>::size components: 1 in 2D, 3 in 3D (not yet built).
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace ember::dem {

template <int Dim>
struct ParticleStore {
  static_assert(Dim == 2, "only the 2D particle store is built so far");
  static constexpr int dim = Dim;

  // Kinematics.
  std::vector<double> x[Dim];  // position of the centre [m]
  std::vector<double> v[Dim];  // velocity [m/s]
  std::vector<double> omega;   // angular velocity about the plane normal [rad/s]

  // Loads, rebuilt every step by the contact kernels.
  std::vector<double> force[Dim];  // contact + gravity + external [N]
  std::vector<double> torque;      // contact torque [N m]
  std::vector<double> heat_rate;   // conduction into the particle [W]

  // Loads from outside the DEM (gas drag, buoyancy, gas-particle convection), held over sub-steps.
  std::vector<double> external_force[Dim];  // [N]
  std::vector<double> external_heat_rate;   // [W]

  // Properties.
  std::vector<double> radius;         // [m]
  std::vector<double> mass;           // [kg], rho pi d^3 / 6
  std::vector<double> inertia;        // [kg m^2], m d^2 / 10
  std::vector<double> heat_capacity;  // m c_p [J/K]
  std::vector<double> temperature;    // [K]

  // Global id: stable across re-sorting, restarts and (later) MPI ranks.
  std::vector<std::int64_t> id;

  // The gas cell the coupling last found the centre in (-1: none yet), where its next search
  // starts (coupling::VoidFraction). Kept here, in the particles' order, so that the search
  // reads it in sequence and it follows the re-sorts. A hint, never an input to the physics
  // (the search gives the same cell from any start): mutable, as finding a particle does not
  // change it. Not written to checkpoints.
  mutable std::vector<std::int32_t> cell_hint;

  [[nodiscard]] std::size_t size() const { return radius.size(); }

  void reserve(std::size_t n);
  // Appends a particle at rest with zero loads.
  void add(std::int64_t particle_id, const Vec<Dim>& position, double particle_radius,
           double particle_mass, double particle_inertia, double particle_heat_capacity,
           double particle_temperature);
  // Reorders every array: new index i holds what old index order[i] held.
  void permute(const std::vector<std::uint32_t>& order);

  [[nodiscard]] Vec<Dim> position(std::size_t i) const {
    Vec<Dim> p;
    for (int k = 0; k < Dim; ++k) p[k] = x[k][i];
    return p;
  }
  [[nodiscard]] Vec<Dim> velocity(std::size_t i) const {
    Vec<Dim> p;
    for (int k = 0; k < Dim; ++k) p[k] = v[k][i];
    return p;
  }
};

using ParticleStore2 = ParticleStore<2>;

}  // namespace ember::dem
