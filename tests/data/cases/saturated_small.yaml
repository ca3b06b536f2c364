# A small saturated dam break for the coupled mixture solver's program-level tests (restart).
name: saturated_small
grid: {origin: [-0.3, 0.0], extent: [0.9, 0.25], cells: [45, 13]}
time: {end: 0.3, cfl: 0.5, max_dt: 0.002}
materials:
  mix: {model: saturated_mixture, density: 1278.52, friction_angle_deg: 35.0, cohesion: 0.5,
        consistency: 0.3, flow_index: 0.33}
  water: {density: 1000.0, viscosity: 1.0e-3}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions: [{type: box, material: mix, min: [-0.3, 0.0], max: [0.0, 0.15]}]
boundaries: {x_max: open, z_max: open, z_min: {type: coulomb_slip, friction_coefficient: 0.4}}
gate: {position: 0.0, motion: two_stage, acceleration_time: 0.013, speed: 8.0}
mixture:
  solid_fraction: 0.66
  grain_density: 1422.0
  water_material: water
  water_regions: [{type: box, min: [-0.3, 0.0], max: [0.0, 0.12]}]
  rest: {porosity: 0.34, permeability: 2.4e-9}
  moving: {porosity: 0.42, permeability: 2.4e-8, speed_threshold: 0.01}
output:
  fields: [gamma, water_gamma, velocity, water_velocity, pressure, pore_pressure]
  field_interval: 0.1
  checkpoint_interval: 0.1
  monitors: [volume, pore_water_volume, front, mixture_max_speed, upstream_volume, downstream_volume,
             gate_discharge, water_gate_discharge]
  profile_times: [0.2]
solver: {type: coupled_mixture}
