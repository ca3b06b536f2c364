# expect: richards.sources[0].file: time series 'richards_series_short.csv' covers t = 0 to 5 s, not the whole run, 0 to 10 s (time.end)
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
    - name: pump
      type: well
      region: {type: box, min: [0.5, 0.2], max: [0.7, 0.4]}
      file: richards_series_short.csv
