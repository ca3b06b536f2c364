# A tailings-dam cross-section (Richards, 2-D) under a rising pond, drained at the toe. The
# section is 60 m long and 12 m high on an impervious foundation: tailings (silt, Ks = 1e-6 m/s)
# against the upstream face x = 0, the compacted embankment (silty sand, Ks = 1e-5 m/s, layered:
# K_v = K_h / 5) from x = 35 m, a toe drain (a gravel blanket: a drain region of conductance
# 1e-3 m/s, 100 Ks of the embankment) over x in [54, 60] m, z in [0, 1] m. The pond is a patch of
# the upstream face up to the crest (z <= 11 m; no flow above) with its level as a time series
# (cases/data/tailings_pond_level.csv: 4 m to 10 m over a year, then held); the downstream face
# is a seepage face, whose outflow shows where the drain does not keep the phreatic surface
# inside the dam. Two years; phreatic surfaces every 90 days; fluxes of the pond, the drain and
# the downstream face in the monitors. Plots: scripts/plot_groundwater.py runs/tailings_dam_toe_drain
name: tailings_dam_toe_drain
description: "Tailings dam cross-section, rising pond on the upstream face, toe drain (Richards)"
grid:
  extent: [60.0, 12.0]
  cells: [60, 24]
time:
  end: 63072000                        # 2 years
  max_dt: 864000                       # 10 days
  initial_dt: 100
solver:
  type: richards
richards:
  soils:
    tailings: {model: van_genuchten, theta_r: 0.05, theta_s: 0.42, alpha: 1.0, n: 1.6,
               saturated_conductivity: 1.0e-6}
    embankment: {model: van_genuchten, theta_r: 0.04, theta_s: 0.36, alpha: 3.0, n: 2.0,
                 saturated_conductivity: 1.0e-5, anisotropy: [1.0, 0.2]}
  soil: tailings
  soil_regions:
    - {soil: embankment, min: [35.0, 0.0], max: [60.0, 12.0]}
  initial: {total_head: 4.0}           # a water table at the starting pond level
  boundaries:
    x_min:
      type: no_flow                    # the crest above the pond's highest level
      patches:
        - {name: pond, z: [0, 11], type: seepage, level_file: data/tailings_pond_level.csv}
    x_max: seepage
  sources:
    - {name: toe_drain, type: drain, conductance: 1.0e-3,
       region: {type: box, min: [54.0, 0.0], max: [60.0, 1.0]}}
  profiles:
    - {name: section_x30m, x: 30.0}
output:
  fields: [h, total_head, saturation, darcy_flux]
  field_interval: 15552000
  profile_times: [0, 7776000, 15552000, 23328000, 31104000, 47088000, 63072000]
  monitor_interval: 432000
  monitors: [mass_balance, balance_residual, storage_change, pond_inflow, pond_outflow,
             toe_drain_outflow, x_max_outflow, pond_inflow_volume, toe_drain_outflow_volume,
             x_max_outflow_volume, exit_height, nonlinear_iterations, substeps]
