train:
  methods:
    stl_sft: {optim: {lr: 3.0e-5}}
    stl_sft_seed2: {optim: {lr: 3.0e-5}}
    stl_sft_seed3: {optim: {lr: 3.0e-5}}
