# expect: richards.soils.sand.model: unknown value 'gardner' (allowed: van_genuchten, brooks_corey, haverkamp)
# expect-line: 13
name: broken
grid:
  extent: [0.01, 0.5]
  cells: [1, 10]
time:
  end: 10.0
solver:
  type: richards
richards:
  soils:
    sand: {model: gardner, theta_r: 0.1}
  initial: {head: -1.0}
