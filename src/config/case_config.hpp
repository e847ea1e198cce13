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
  double gas_interval = 0;        // [s] between gas-field snapshots; 0 writes none
};

// A gas boundary condition on one mesh patch. The flow, turbulence and energy conditions follow
// from the type (docs/coupling.md): velocity_inlet (fixed velocity, k and epsilon from the
// intensity and length scale, fixed temperature), pressure_outlet (fixed pressure, zero
// gradient for the rest), wall (no slip, wall functions; adiabatic, or at `temperature`), slip
// (symmetry plane, adiabatic).
struct GasBoundaryConfig {
  std::string patch;
  std::string type;
  Vec2 velocity{};          // velocity_inlet [m/s]
  double pressure = 0;      // pressure_outlet [Pa]
  double temperature = 0;   // [K]; velocity_inlet, or a wall kept at it (0: adiabatic)
  double intensity = 0.05;  // velocity_inlet: turbulence intensity [-]
  double length_scale = 0;  // velocity_inlet: turbulence length scale [m]
};

// The gas phase (Eqs. 18-23): air by default (DESIGN.md, Table 1 of the paper).
struct GasConfig {
  double density = 1.225;             // rho_f [kg/m3]
  double viscosity = 1.72e-5;         // mu [Pa s]
  double conductivity = 0.0242;       // k_f [W/m/K]
  double heat_capacity = 1006;        // c_f [J/kg/K]
  double initial_temperature = 0;     // [K]
  Vec2 initial_velocity{};            // [m/s]
  std::string turbulence;             // registry name: k_epsilon | laminar
  std::string convection;             // registry name: linear_upwind | upwind | central
  std::string energy_convection;      // the same, for the energy equation
  std::int64_t outer_iterations = 1;  // SIMPLEC iterations per time step
  double velocity_relaxation = 1.0;
  double momentum_tolerance = 1e-6;  // relative residual of the linear solvers
  double pressure_tolerance = 1e-8;
  std::string pressure_solver;  // linear solver registry name (cfd/linear_solver.hpp)
  std::string momentum_solver;  // the same, for the momentum equations
  std::string scalar_solver;    // the same, for k, epsilon and energy
  bool energy = true;           // solve Eq. 23
  bool gravity = true;          // alpha rho_f g in Eq. 19
  std::vector<GasBoundaryConfig> boundaries;
};

// How particles and gas exchange momentum and heat (Eqs. 20, 24-33).
struct CouplingConfig {
  std::int64_t dem_steps = 10;      // DEM steps per CFD step; the CFD step is their span
  std::string drag;                 // registry name: di_felice
  std::string heat_transfer;        // registry name: ranz_marshall
  double void_fraction_min = 0.3;   // lower bound of alpha_f
  std::int64_t sample_points = 16;  // per particle, for its share in each cell
  double smoothing_width = 0;       // [m], 0: no smoothing (coupling/smoothing.hpp)
  std::string gas_at_particle;      // cell_shares or linear (coupling/exchange.hpp)
};

// The immersed tube and its heat transfer coefficient (Eqs. 34-35).
struct TubeConfig {
  std::string patch;
  Vec2 centre{};
  std::int64_t bins = 24;
  double statistics_start = 0;  // run-phase time from which the averages count [s]
  double probes_interval = 0;   // [s] between rows of probes.csv
  double block_time = 1.0;      // [s] per block of the time averages' standard errors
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
  std::optional<GasConfig> gas;  // absent: particles only
  CouplingConfig coupling;
  std::optional<TubeConfig> tube;
};

// Reads, checks against the schema and returns the case. Throws ember::InputError with a message
// naming the file, the line, the key path, the value and what is allowed.
CaseConfig load_case(const std::filesystem::path& file);

// The case with every default filled in, as YAML text (for the run log). load_case() of this text
// gives the same case back.
std::string resolved_yaml(const CaseConfig& config);

// How the resolved case a checkpoint was written with (`written`) compares with the resolved
// case now (`now`, the same file loaded by this version of ember). Keys that this version knows
// and the writer did not appear in `now` only, at their defaults: they are `added` (their lines),
// and the cases still match. Any other difference is `mismatch`: "line N of the resolved case:
// checkpoint '...', case '...'" at the first one.
struct ResolvedCaseComparison {
  std::vector<std::string> added;
  std::optional<std::string> mismatch;
};
ResolvedCaseComparison compare_resolved(const std::string& written, const std::string& now);

}  // namespace ember::config
