train:
  objectives:
    flow_matching:
      shared_starts: 4
