// Assembling a simulation from a case file: the only code that sees every module.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

#include "config/case_config.hpp"
#include "coupling/coupled_solver.hpp"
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
  // The gas phase and its coupling, when the case has a gas block.
  std::optional<coupling::GasPhase> gas;
  coupling::CouplingSettings coupling;
  // The tube's temperature (its gas boundary's), when the case has a tube block.
  double tube_temperature = 0;
};

CaseSetup prepare_case(const std::filesystem::path& case_file);

// Where a run starts: a new bed (fill.count particles inserted at random in fill.region) or the
// restart file's particles, time and contact histories.
struct InitialState {
  dem::ParticleStore2 particles;
  double time = 0;
  // Contact histories, when the restart file has them (the particles then carry their loads).
  std::optional<dem::DemSolver::ContactHistories> histories;
};
InitialState initial_state(const CaseSetup& setup);

dem::DemSolver make_solver(const CaseSetup& setup, InitialState state);

}  // namespace ember::app
