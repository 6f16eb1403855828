render:
  resolution: 32
train:
  methods:
    base_scratch:
      optim: {lr: 0.002, batch_size: 64}
