# expect: richards.sources[0].region.type: cylinder regions exist only in 3-D cases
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
    - name: well
      type: well
      region: {type: cylinder, centre: [1.0, 0.5], radius: 0.1, z: [0, 1]}
      rate: -1.0e-6
