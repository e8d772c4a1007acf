name: unknown_section
firmware: hello
expekt:
  - metric: run.exit_code
    equals: 0
