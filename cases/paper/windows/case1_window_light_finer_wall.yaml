# case1_window_light_fine_wall.yaml with the first cell on the tube halved again, 0.0625 mm in place of
# 0.125 mm (the layer still 2 mm thick, ratio 1.2): is the bed's h gas converged with the wall cell
# (docs/results.md, "Cases 1-5 on the cases' mesh")?
# case1_window_light.yaml with the quadrangles on the tube 0.125 mm thick at the wall in place of
# 0.25 mm (8,782 cells; the mesh of cases/paper/caseN.yaml since session 8): does the bed's h gas
# on top of the tube, where the cap of slow beads
# makes the gas's thermal layer some 0.2 mm thick, depend on the first cell (docs/results.md,
# "A lighter mesh")?
# Case 1 of the paper (Table 2): 17,100 glass beads of 1 mm, inlet gas velocity 1.2 m/s
# (u_mf 0.62 m/s from Ergun at a voidage of 0.41, DESIGN.md). One run fills the bed at random,
# lets it settle around the tube (written as packed_bed.h5), then switches the gas on for 20 s;
# the statistics around the tube count from 10 s. Run by tools/sweep_paper.sh with the other
# four; see README.md beside this file.
name: case1_window_light_finer_wall
mesh:
  file: ../bed_with_tube.geo        # 150 mm x 750 mm, tube of 40 mm
  # tube centre 80 mm above the distributor (DESIGN.md); cells of 0.25 mm on the tube, where the
  # gas-tube h of the quick case converges with smoothing (docs/results.md)
  parameters: {tube_y: 0.08, tube_cell_size: 0.0000625, tube_layer_thickness: 0.002,
               tube_face_size: 0.0005, freeboard_cell_size: 0.012}
walls:
  - patch: inlet
  - patch: walls
  - patch: outlet
  - patch: tube
    thermal: fixed
    temperature: 373.0
gravity: [0.0, -9.81]
particles:                       # glass, Table 1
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
  settle_kinetic_energy: 2.0e-11  # J per particle: about 5 mm/s
  max_time: 3.0
restart:
  write: packed_bed.h5
gas:                             # air, Table 1
  boundaries:
    - {patch: inlet, type: velocity_inlet, velocity: [0.0, 1.2], temperature: 273}
    - {patch: outlet, type: pressure_outlet}
    - {patch: walls, type: wall}
    - {patch: tube, type: wall, temperature: 373.0}
coupling:
  dem_steps: 10                  # gas step 5e-5 s (Table 2)
  smoothing_width: 0.002         # 2 d_p: the void fraction stays the bed's in cells under a bead
tube:
  patch: tube
  centre: [0.075, 0.08]
  statistics_start: 1.0             # a short window (docs/results.md): the paper averages 10-20 s
run:
  end_time: 2.5
output:
  particles_interval: 0.1
  gas_interval: 0.1
checkpoint:
  interval: 0.1
  keep: 3
