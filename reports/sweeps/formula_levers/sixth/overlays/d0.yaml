train:
  objectives:
    flow_matching:
      spec_dropout: 1.0e-9
