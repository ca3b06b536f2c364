# expect: YAML syntax error
# (line depends on yaml-cpp's error recovery)
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
	end: 1.0
materials:
  water: {density: 1000}
