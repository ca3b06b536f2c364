# expect: richards.sources[0].region: the region holds no cell centre
# expect-line: 19
name: broken
grid:
  extent: [2.0, 1.0]
  cells: [20, 10]
time:
  end: 10.0
solver:
  type: richards
richards:
  soils:
    sand: {model: van_genuchten, theta_r: 0.1, theta_s: 0.4, alpha: 3.0, n: 2.0, saturated_conductivity: 1.0e-5}
  initial: {head: -1.0}
  sources:
    - name: toe
      type: drain
      conductance: 1.0e-3
      region: {type: box, min: [0.0, 0.0], max: [0.04, 0.04]}
