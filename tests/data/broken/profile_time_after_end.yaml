# expect: output.profile_times[0]: out of range: must be in [0, 1], got '2'
# expect-line: 12
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
output:
  profile_times: [2]
