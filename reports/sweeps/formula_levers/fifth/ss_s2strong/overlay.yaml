train:
  objectives:
    flow_matching: {shared_starts: 8, shared_weight: 3}
    ipo: {reversed_windows: 4, anchor_weight: 10.0, flight_weight: 50.0}
  methods:
    stl_sft: {steps: 2000}
    logic_vla: {steps: 600, optim: {lr: 1.0e-4, window_gap: 1.0}}
