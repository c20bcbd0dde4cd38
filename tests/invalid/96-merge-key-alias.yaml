# A merge key is an alias too ("<<: *base"), refused like any other.
base: &base {width: 8, height: 8}
lattice:
  <<: *base
robot: {start: [0, 0], goal: [7, 7]}
