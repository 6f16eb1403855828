train:
  methods:
    stl_sft: {optim: {spec_lr_scale: 30}}
