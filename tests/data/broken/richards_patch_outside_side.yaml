# expect: richards.boundaries.x_max.patches[0].z: [0.3, 0.6] lies outside side x_max, which spans z from 0 to 0.5
# expect-line: 19
name: broken
grid:
  extent: [0.2, 0.5]
  cells: [4, 10]
time:
  end: 10.0
solver:
  type: richards
richards:
  soils:
    sand: {model: van_genuchten, theta_r: 0.1, theta_s: 0.4, alpha: 3.0, n: 2.0, saturated_conductivity: 1.0e-5}
  initial: {head: -1.0}
  boundaries:
    x_max:
      type: no_flow
      patches:
        - {name: pond, z: [0.3, 0.6], type: total_head, value: 0.4}
