# Gas boundaries of every type (with the keys that go with each): resolved_yaml must leave
# out the keys of the other types, or the resolved case (run logs, checkpoints) is refused.
name: minimal
mesh:
  file: bed.geo
walls:
  - patch: walls
particles:
  diameter: 1.0e-3
  density: 2600
  conductivity: 0.77
  heat_capacity: 800
  initial_temperature: 273
contact:
  normal_stiffness: 1.0e4
  restitution: 0.9
  sliding_friction: 0.3
dem:
  time_step: 5.0e-6
fill:
  count: 100
  region: {min: [0.0, 0.12], max: [0.15, 0.7]}
  settle_kinetic_energy: 1.0e-10
  max_time: 3.0
gas:
  boundaries:
    - {patch: inlet, type: velocity_inlet, velocity: [0.0, 1.2], temperature: 273, intensity: 0.05}
    - {patch: outlet, type: pressure_outlet, pressure: 10}
    - {patch: walls, type: wall}
    - {patch: tube, type: wall, temperature: 373.0}
    - {patch: side, type: slip}
