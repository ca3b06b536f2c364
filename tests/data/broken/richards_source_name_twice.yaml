# expect: richards.sources[1].name: source name 'well' is used twice (a source has it)
# expect-line: 18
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
    - {name: well, type: well, rate: 1.0e-6, region: {type: box, min: [0.5, 0.2], max: [0.7, 0.4]}}
    - type: drain
      name: well
      conductance: 1.0e-3
      region: {type: box, min: [1.0, 0.0], max: [1.2, 0.2]}
