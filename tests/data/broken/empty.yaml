# expect: the case file is empty
# expect-line: 1
