train:
  methods:
    base_scratch: {steps: 8250}
