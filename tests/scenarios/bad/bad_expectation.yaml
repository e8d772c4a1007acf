name: bad_expectation
firmware: hello
expect:
  - metric: run.exit_code
    approx: 0
