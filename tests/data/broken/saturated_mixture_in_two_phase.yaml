# expect: solver 'two_phase' has no pore pressure for 'slurry' (saturated_mixture): that needs the coupled mixture solver
# expect-line: 14
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  slurry: {model: saturated_mixture, density: 1900, friction_angle_deg: 30, cohesion: 0.3, consistency: 0.1, flow_index: 1}
  air: {density: 1.0, viscosity: 1.8e-5}
initial:
  regions: [{type: box, material: slurry, min: [0, 0], max: [0.5, 0.5]}]
solver:
  type: two_phase
