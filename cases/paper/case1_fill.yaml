# Case 1 of the paper (Table 2), particle part: fill the bed with 17,100 glass beads of 1 mm
# and let them settle around the tube; the packed bed is written as packed_bed.h5, the restart
# file the gas-on runs start from.
name: case1_fill
mesh:
  file: bed_with_tube.geo        # 150 mm x 750 mm, tube of 40 mm
  parameters: {tube_y: 0.08}     # tube centre 80 mm above the distributor (DESIGN.md)
walls:
  - patch: inlet
  - patch: walls
  - patch: outlet
  - patch: tube
    thermal: fixed
    temperature: 373.0
gravity: [0.0, -9.81]
particles:
  diameter: 1.0e-3
  density: 2600
  conductivity: 0.77
  heat_capacity: 800
  initial_temperature: 273
contact:
  model: linear_spring_dashpot
  normal_stiffness: 1.0e4        # Eq. 36: dt = 5e-6 s is below T_s/10 = 7.3e-6 s
  restitution: 0.9
  sliding_friction: 0.3
  rolling_friction: 5.0e-5
dem:
  time_step: 5.0e-6
fill:
  count: 17100
  region: {min: [0.0005, 0.0005], max: [0.1495, 0.35]}
  seed: 1
  settle_kinetic_energy: 2.0e-11
  max_time: 3.0
restart:
  write: packed_bed.h5
run:
  end_time: 0.0
output:
  particles_interval: 0.05
