# Case 5 of the paper (Table 2): 68,400 glass beads of 0.5 mm, inlet gas velocity 1.2 m/s
# (u_mf 0.24 m/s from Ergun at a voidage of 0.41, DESIGN.md). One run fills the bed at random,
# lets it settle around the tube (written as packed_bed.h5), then switches the gas on for 20 s;
# the statistics around the tube count from 10 s. Run by tools/sweep_paper.sh with the other
# four; see README.md beside this file.
name: case5
mesh:
  file: bed_with_tube.geo        # 150 mm x 750 mm, tube of 40 mm
  # tube centre 80 mm above the distributor (DESIGN.md); a 2 mm layer of quadrangles on the tube,
  # 0.125 mm thick at the wall and 0.5 mm along it, and cells growing to 12 mm above y = 0.3 m:
  # 8,782 cells (docs/results.md, "A lighter mesh": finer across the wall than the 0.25 mm
  # triangles before it, which took 12,710)
  parameters: {tube_y: 0.08, tube_cell_size: 0.000125, tube_layer_thickness: 0.002,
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
  diameter: 0.5e-3
  density: 2600
  conductivity: 0.77
  heat_capacity: 800
  initial_temperature: 273
contact:
  model: linear_spring_dashpot
  normal_stiffness: 2.0e3        # Eq. 36: dt = 5e-6 s is below T_s/10 = 5.8e-6 s
  restitution: 0.9
  sliding_friction: 0.3
  rolling_friction: 5.0e-5
dem:
  time_step: 5.0e-6
  # Verlet skin 0.5 d (the default is 0.25 d): in the bubbling bed some beads move at 1.7 m/s,
  # and with 0.125 mm the lists were rebuilt every 7 steps; with 0.25 mm every 14, and the
  # coupled step took 7% less (docs/results.md, "Cost", session 11)
  skin: 2.5e-4
fill:
  count: 68400
  region: {min: [0.0005, 0.0005], max: [0.1495, 0.35]}
  seed: 1
  settle_kinetic_energy: 2.5e-12  # J per particle: about 5 mm/s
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
  smoothing_width: 0.001         # 1 mm, 2 d_p: the void fraction stays the bed's in cells under a bead
tube:
  patch: tube
  centre: [0.075, 0.08]
  statistics_start: 10.0
run:
  end_time: 20.0
output:
  particles_interval: 0.25
  gas_interval: 0.25
checkpoint:
  interval: 0.5
  keep: 3
