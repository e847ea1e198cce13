// Assembling a simulation from a case file: the only code that sees every module.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "config/case_config.hpp"
#include "dem/dem_solver.hpp"
#include "dem/insertion.hpp"
#include "mesh/mesh.hpp"

namespace ember::app {

// Everything `ember check` verifies before any work: the case, its mesh, its walls, the contact
// law, the time step (Eq. 36) and the restart file if one is read.
struct CaseSetup {
  config::CaseConfig config;
  mesh::Mesh mesh;
  dem::WallSet walls;
  std::vector<std::array<Vec2, 2>> domain;
  dem::DemSettings settings;
  dem::ContactParameters contact;
  dem::ParticleMaterial material;
};

CaseSetup prepare_case(const std::filesystem::path& case_file);

// Particles of a new bed (fill.count inserted at random in fill.region) or of the restart file.
dem::ParticleStore2 initial_particles(const CaseSetup& setup, double& start_time);

dem::DemSolver make_solver(const CaseSetup& setup, dem::ParticleStore2 particles,
                           double start_time);

}  // namespace ember::app
