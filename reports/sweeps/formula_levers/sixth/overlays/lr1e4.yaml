train:
  methods:
    stl_sft: {optim: {lr: 1.0e-4}}
    stl_sft_seed2: {optim: {lr: 1.0e-4}}
    stl_sft_seed3: {optim: {lr: 1.0e-4}}
