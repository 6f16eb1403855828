train:
  objectives:
    flow_matching:
      spec_dropout: 0.2
