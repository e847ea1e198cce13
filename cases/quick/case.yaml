# The quick case: a small bed with a hot tube, filled with 3,000 glass beads of 1 mm that fall
# and settle around the tube; then air blows in at 1.2 m/s (about twice u_mf, as Case 1 of the
# paper) and the bed lifts and starts to bubble around the hot tube (0.15 s). About a minute on
# two cores.
# See README.md beside this file.
name: quick
mesh:
  file: bed_with_tube.geo        # 60 mm x 200 mm, tube of 12 mm at y = 35 mm
  parameters: {cell_size: 0.005, tube_cell_size: 0.001}  # 1,556 cells: 5 d, 1 d on the tube
walls:
  - patch: inlet                 # the distributor plate: particles rest on it
  - patch: walls
  - patch: outlet
  - patch: tube
    thermal: fixed
    temperature: 373.0
gravity: [0.0, -9.81]
particles:                       # glass, Table 1 of the paper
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
  count: 3000
  region: {min: [0.0005, 0.045], max: [0.0595, 0.195]}
  seed: 1
  settle_kinetic_energy: 2.0e-11 # J per particle: about 5 mm/s
  max_time: 2.0
restart:
  write: packed_bed.h5
run:
  end_time: 0.15
gas:                             # air, Table 1 of the paper
  boundaries:
    - {patch: inlet, type: velocity_inlet, velocity: [0.0, 1.2], temperature: 273}
    - {patch: outlet, type: pressure_outlet}
    - {patch: walls, type: wall}
    - {patch: tube, type: wall, temperature: 373.0}
coupling:
  dem_steps: 10                  # gas step 5e-5 s, as the paper
tube:
  patch: tube
  centre: [0.030, 0.035]
  statistics_start: 0.05         # s of the run phase
output:
  particles_interval: 0.025
  gas_interval: 0.025
checkpoint:
  interval: 0.05                 # s of simulated time; ember resume continues from the newest
  keep: 2
