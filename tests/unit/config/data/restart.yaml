# A valid case that starts from a packed bed instead of filling; the restart path is relative to
# this file's folder.
name: from_restart
mesh:
  file: ./sub/../bed.geo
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
restart:
  read: packed.h5
run:
  end_time: 1.5
