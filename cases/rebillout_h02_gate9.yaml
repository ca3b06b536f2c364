# Dry granular dam break of Rebillout et al. (dissertation §4.8, Tables 4.1-4.2): PET pellets
# (d = 2.867 mm, grain density 1422 kg/m3, solid fraction 0.66, bulk density 938 kg/m3), constant
# friction mu = 0.56 (friction angle atan 0.56 = 29.249 deg), column H0 = 0.2 m filling the full
# 3.24 m reservoir (x < 0); gate lifted with eq 4.21 (t0 = 0.013 s, v0 = 9 m/s).
# 7.5 mm cells, no-slip bed (as the dissertation), to t = 1.5 s (the deposit). Profiles at the
# times of Fig 4.5. Viscosity floor rho sqrt(g) d^1.5 = 0.451 Pa s, the grain-scale floor of
# Lagree et al. (2011) and the Gerris mu(I) example (keeps the thin front from acting as water). Plot: scripts/plot_run.py runs/rebillout_h02_gate9 --xlim=-1,1.3
name: rebillout_h02_gate9
grid:
  origin: [-3.24, 0.0]
  extent: [4.5, 0.5025]
  cells: [600, 67]
time:
  end: 1.5
  cfl: 0.5
  max_dt: 0.002
physics:
  slope_deg: 0.0
materials:
  pet: {model: constant_friction, density: 938.0, friction_angle_deg: 29.249,
        viscosity_min: 0.451}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: pet, min: [-3.24, 0.0], max: [0.0, 0.2]}
boundaries:
  x_min: no_slip
  x_max: no_slip
  z_min: no_slip
  z_max: open
gate:
  position: 0.0
  motion: two_stage
  acceleration_time: 0.013
  speed: 9
output:
  fields: [gamma, velocity, pressure, viscosity, strain_rate, yield_function]
  field_interval: 0.1
  monitors: [volume, kinetic_energy, front, gate_lip, linear_iterations, pressure_clipped_cells]
  profile_times: [0.02, 0.04, 0.18, 0.28, 0.5, 0.64, 0.75, 1.5]
solver:
  type: two_phase
