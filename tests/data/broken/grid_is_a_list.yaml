# expect: grid: expected a map of keys, got a list
# expect-line: 4
name: broken
grid: [1, 2]
time:
  end: 1.0
