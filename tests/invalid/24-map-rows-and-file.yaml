map: {rows: [".."], file: maps/tiny.map}
robot: {start: [0, 0], goal: [1, 0]}
