train:
  objectives:
    flow_matching:
      noise_draws: 4
