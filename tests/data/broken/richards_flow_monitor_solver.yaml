# expect: output.monitors[0]: monitor 'x_min_inflow' needs solver type 'richards'
# expect-line: 9
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time: {end: 1.0}
output:
  monitors: [x_min_inflow]
