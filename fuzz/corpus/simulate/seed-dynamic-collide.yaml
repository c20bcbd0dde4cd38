name: collide
lattice: {width: 12, height: 8}
dt_s: 0.1
robot: {start: [0, 0], goal: [11, 7]}
obstacles:
  - {id: a, type: dynamic, shape: {circle: 0.4}, pose: {position_m: [3, 4]}, dynamic: {velocity_mps: [2, 0], friction: 10, restitution: 1}}
  - {id: b, type: dynamic, shape: {box: [0.8, 0.6]}, pose: {position_m: [8, 4], angle_deg: 30}, dynamic: {velocity_mps: [-2, 0], friction: 10, density_kgpm2: 1000000}}
  - {id: w, type: waypoints, shape: {polygon: [[0, 0], [1, 0], [0.5, 1]]}, waypoints: {points_m: [[2, 2], [10, 2]], speed_mps: 1000000, mode: pingpong}}
  - {id: v, type: velocity, shape: {circle: 0.3}, pose: {position_m: [6, 6], angle_deg: -1000000}, velocity_mps: [1000000, -1000000], angular_velocity_dps: 1000000}
  - {id: c, type: crawler, crawler: {cells: [[5, 0], [5, 1]], move_probability: 1}}
