# Saturated granular dam break of Rebillout et al. (dissertation chapter 6, Tables 6.1-6.2):
# water-saturated PET pellets (d = 2.867 mm, grain density 1422 kg/m3, solid fraction 0.66:
# mixture density 0.66 x 1422 + 0.34 x 1000 = 1278.52 kg/m3, eq 6.4) released by a gate pulled
# at 8 m/s. Mixture rheology eq 6.7 (made dimensionally consistent, docs/case-format.md):
# friction angle 30.0 deg, cohesion c = 0.5 Pa, consistency k = 0.3, flow index n = 0.33. Pore
# water through the grains (eqs 6.10-6.12): porosity 0.34 and k = 2.4e-9 m2 at rest, 0.42 and
# 2.4e-8 m2 where the mixture moves faster than 0.01 m/s (§6.3). Domain 3.93 x 0.5 m, 1 cm cells
# (§6.3), Coulomb-slip bed for the mixture, slip for the water, wall upstream, open top and
# downstream end.
# Not in the dissertation's text, chosen here (say so when comparing): the column height
# H0 = 0.3 m, the gate at x = 0 with 1.93 m of reservoir upstream (the facility's is 3.24 m), the
# bed friction coefficient 0.4, the acceleration time of the gate 0.013 s (that of the dry runs,
# Table 4.2). The shortened reservoir, checked against a 3.24 m one (c = 0.5 Pa, 2026-12-14):
# the same front to 0.1 mm up to 2.5 s and the same profile to 0.2 mm downstream of x = -1 m;
# the expansion reaches the back wall near 2.5 s, where h(-1.925) is 0.228 m against 0.246 m.
# Plot: scripts/plot_saturated.py runs/saturated_pet_phi30 --xlim=-1.93,2 (one run),
# scripts/plot_run.py runs/saturated_pet_phi30 runs/saturated_pet_c05 (Fig 6.11)
name: saturated_pet_phi30
grid:
  origin: [-1.93, 0.0]
  extent: [3.93, 0.5]
  cells: [393, 50]
time:
  end: 2.5
  cfl: 0.5
  max_dt: 0.001
materials:
  pet_mixture: {model: saturated_mixture, density: 1278.52, friction_angle_deg: 30.0,
                cohesion: 0.5, consistency: 0.3, flow_index: 0.33}
  water: {density: 1000.0, viscosity: 1.0e-3}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: pet_mixture, min: [-1.93, 0.0], max: [0.0, 0.3]}
boundaries:
  x_min: no_slip
  x_max: open
  z_min: {type: coulomb_slip, friction_coefficient: 0.4}
  z_max: open
gate:
  position: 0.0
  motion: two_stage
  acceleration_time: 0.013
  speed: 8.0
mixture:
  solid_fraction: 0.66
  grain_density: 1422.0
  water_material: water
  water_regions:
    - {type: box, min: [-1.93, 0.0], max: [0.0, 0.3]}
  rest: {porosity: 0.34, permeability: 2.4e-9}
  moving: {porosity: 0.42, permeability: 2.4e-8, speed_threshold: 0.01}
output:
  fields: [gamma, water_gamma, velocity, water_velocity, pressure, pore_pressure,
           effective_pressure, viscosity, mixture_porosity]
  field_interval: 0.1
  monitors: [volume, grain_volume, pore_water_volume, water_boundary_inflow,
             water_clipped_volume, kinetic_energy, front, gate_lip, upstream_volume,
             downstream_volume, gate_discharge, water_gate_discharge, mixture_max_speed,
             boundary_inflow, linear_iterations,
             water_linear_iterations]
  profile_times: [0.2, 0.4, 0.6, 0.7, 0.8, 1.2, 2.5]
solver:
  type: coupled_mixture
