render:
  resolution: 32
train:
  methods:
    base_scratch:
      optim: {lr: 0.003, batch_size: 64}
