// Particles as VTK XML PolyData (.vtp) that ParaView opens: one vertex cell per particle, binary
// arrays in a raw appended block (fast to write, small, and exact: no text round trip).
#pragma once

#include <filesystem>

#include "dem/particle_store.hpp"

namespace ember::io {

// Writes `particles` at simulated `time` to `path`, atomically (a stopped run never leaves half a
// file). Points are (x, y, 0) [m]; PointData: velocity (3 components, z = 0) [m/s],
// angular_velocity (3 components, x = y = 0) [rad/s], diameter [m], temperature [K], id (Int64);
// FieldData: TimeValue [s], the name ParaView's XML readers take as the time of the file.
// Throws ember::Error if the file cannot be written.
void write_particles_vtp(const std::filesystem::path& path, const dem::ParticleStore<2>& particles,
                         double time);

}  // namespace ember::io
