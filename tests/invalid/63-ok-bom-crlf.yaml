name: ok-bom-crlf
lattice: {width: 4, height: 3}
map:
  rows:
    - "...."
    - ".#.."
    - "...."
robot: {start: [0, 0], goal: [3, 2]}
