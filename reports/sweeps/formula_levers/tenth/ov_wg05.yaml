train:
  methods:
    logic_vla: {optim: {window_gap: 0.05}}
    logic_vla_seed2: {optim: {window_gap: 0.05}}
    logic_vla_seed3: {optim: {window_gap: 0.05}}
