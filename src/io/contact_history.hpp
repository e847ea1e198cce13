// What a restart file needs beyond the particles' kinematics for a run to go on exactly: the
// contact histories (group /contacts) and the loads of the last step (group /loads). Without
// them a packed bed restarts with its tangential springs unloaded and slumps.
#pragma once

#include <optional>
#include <string>

#include "dem/dem_solver.hpp"
#include "io/restart.hpp"

namespace ember::io {

// The /contacts and /loads datasets of `solver` (loads in the order of solver.particles()).
RestartExtras resume_extras(const dem::DemSolver& solver);

// Puts the saved loads into `particles` (same order as in the file) and returns the histories;
// nullopt for a file written without them. InputError naming the file and dataset if the
// datasets are missing or disagree in length.
std::optional<dem::DemSolver::ContactHistories> resume_state_from(const RestartExtras& extras,
                                                                  dem::ParticleStore2& particles,
                                                                  const std::string& file);

}  // namespace ember::io
