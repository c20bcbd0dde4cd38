image: free8.pgm
resolution: 0.05
origin: [-1.0, -1.0