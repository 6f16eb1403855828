policy:
  spec_monitor: true
train:
  objectives:
    ipo: {reversed_windows: 4, anchor_weight: 10.0, flight_weight: 50.0}
  methods:
    logic_vla: {steps: 1000, optim: {lr: 1.0e-4, window_gap: 0.05}}
    logic_vla_seed2: {steps: 1000, optim: {lr: 1.0e-4, window_gap: 0.05}}
    logic_vla_seed3: {steps: 1000, optim: {lr: 1.0e-4, window_gap: 0.05}}
