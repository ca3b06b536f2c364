# expect: YAML syntax error: unexpected ','
# expect-line: 4

,
name: broken
