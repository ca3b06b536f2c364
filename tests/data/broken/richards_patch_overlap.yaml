# expect: richards.boundaries.x_max.patches[1]: patch 'upper' overlaps richards.boundaries.x_max.patches[0] ('toe_drain', line 19) over z in [0.2, 0.3]: patches of a side must not overlap
# expect-line: 20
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
        - {name: toe_drain, z: [0, 0.3], type: seepage}
        - {name: upper, z: [0.2, 0.5], type: total_head, value: 0.4}
