# A long thin lattice: each side may be up to 16,777,216 cells, but so may the product.
lattice: {width: 16777217, height: 1}
robot: {start: [0, 0], goal: [7, 0]}
