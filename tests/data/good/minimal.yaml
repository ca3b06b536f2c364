name: minimal
grid:
  extent: [2.0, 1.0]
  cells: [20, 10]
time:
  end: 0.5
