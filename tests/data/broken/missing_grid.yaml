# expect: grid: missing required key
# expect-line: 3
name: broken
time:
  end: 1.0
