// The typed, validated content of a case file. Every member is filled by load_case(): either
// from the file or from the documented default of its schema entry. SI units throughout.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace ember::config {

struct MeshConfig {
  std::filesystem::path file;                // .geo (meshed through the Gmsh API) or .msh; absolute
  std::map<std::string, double> parameters;  // Gmsh .geo parameters (name -> number)
};

// A DEM wall: the boundary faces of one mesh patch (Gmsh physical group).
struct WallConfig {
  std::string patch;
  bool adiabatic = true;
  double temperature = 0.0;  // [K], used when !adiabatic
  // Optional sinusoidal oscillation of the wall: displacement = amplitude * sin(2 pi f t).
  Vec2 oscillation_amplitude{};      // [m]
  double oscillation_frequency = 0;  // [Hz]
};

struct ParticleConfig {
  double diameter = 0;             // [m]
  double density = 0;              // [kg/m3]
  double conductivity = 0;         // [W/m/K]
  double heat_capacity = 0;        // specific, [J/kg/K]
  double initial_temperature = 0;  // [K]
};

struct ContactConfig {
  std::string model;                      // registry name, "linear_spring_dashpot"
  double normal_stiffness = 0;            // k_n [N/m]
  double tangential_stiffness_ratio = 0;  // k_t / k_n, default 2/7
  double restitution = 0;                 // e, (0, 1]
  double sliding_friction = 0;            // f_s
  double rolling_friction = 0;            // f_r [m]
  double rolling_damping_ratio = 0;       // zeta_r, default 0.3
  double wall_conductivity = 0;           // k_pw [W/m/K], default = particles.conductivity
};

struct DemConfig {
  double time_step = 0;  // [s]
  double skin = 0;       // Verlet skin [m], default 0.25 d
  double cell_size = 0;  // linked-cell size [m], default d + skin
};

struct FillConfig {
  std::int64_t count = 0;
  Vec2 region_min{}, region_max{};  // insertion box [m]
  std::uint64_t seed = 1;
  double settle_kinetic_energy = 0;  // mean kinetic energy per particle to stop at [J]
  double max_time = 0;               // give up settling after this simulated time [s]
};

struct RestartConfig {
  std::filesystem::path read;   // empty: none; absolute
  std::filesystem::path write;  // empty: none; relative to the output folder
};

struct RunConfig {
  double end_time = 0;     // simulated time after filling [s]
  double max_speed = 100;  // a particle faster than this stops the run [m/s]
};

struct CheckpointConfig {
  double interval = 0;    // simulated time between checkpoints [s]; 0: none on a schedule
  std::int64_t keep = 3;  // newest checkpoints kept in the output folder
};

struct OutputConfig {
  double particles_interval = 0;  // [s] between particle snapshots; 0 writes none
};

struct CaseConfig {
  std::filesystem::path file;  // the case file itself, absolute
  std::string name;
  int dimension = 2;
  MeshConfig mesh;
  std::vector<WallConfig> walls;
  Vec2 gravity{};
  ParticleConfig particles;
  ContactConfig contact;
  DemConfig dem;
  std::optional<FillConfig> fill;  // exactly one of fill and restart.read is given
  RestartConfig restart;
  RunConfig run;
  OutputConfig output;
  CheckpointConfig checkpoint;
};

// Reads, checks against the schema and returns the case. Throws ember::InputError with a message
// naming the file, the line, the key path, the value and what is allowed.
CaseConfig load_case(const std::filesystem::path& file);

// The case with every default filled in, as YAML text (for the run log). load_case() of this text
// gives the same case back.
std::string resolved_yaml(const CaseConfig& config);

}  // namespace ember::config
