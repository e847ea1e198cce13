# A valid case giving every key.
name: quick
dimension: 2
mesh:
  file: bed.geo
  parameters: {tube_y: 0.08, width: 0.15}
walls:
  - patch: walls
    thermal: adiabatic
  - patch: tube
    thermal: fixed
    temperature: 373.0
    oscillation:
      amplitude: [0.0, 0.002]
      frequency: 50.0
gravity: [0.0, -9.8]
particles:
  diameter: 1.0e-3
  density: 2600
  conductivity: 0.77
  heat_capacity: 800
  initial_temperature: 273
contact:
  model: linear_spring_dashpot
  normal_stiffness: 1.0e4
  tangential_stiffness_ratio: 0.25
  restitution: 0.9
  sliding_friction: 0.3
  rolling_friction: 5.0e-5
  rolling_damping_ratio: 0.2
  wall_conductivity: 1.5
dem:
  time_step: 5.0e-6
  skin: 3.0e-4
  cell_size: 1.5e-3
fill:
  count: 17100
  region: {min: [0.0, 0.12], max: [0.15, 0.7]}
  seed: 7
  settle_kinetic_energy: 1.0e-10
  max_time: 3.0
restart:
  write: packed.h5
run:
  end_time: 20.0
output:
  particles_interval: 0.01
