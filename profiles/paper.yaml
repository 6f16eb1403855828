# Overlay on params.yaml at the paper's scale (a GPU machine; see README).
formulas:
  per_structure:
    train: 60
    unseen_parameter: 2
    unseen_structure: 20
crate:                       # Appendix CRATE "Dataset": the paper's frozen configuration
  n_routes: 5
  route_penalty: 20.0
  timings_per_route: 5       # 5 timings x 6 draws = 30 draws per route
  draws_per_timing: 6
  sigma: 0.1
  attractor_weight: 8.0
  duration_range: [7.0, 15.0]
  degree: 5
  clearance: 0.27
  margin: 0.32
  v_max: 5.0
  a_max: 10.0
  t_max: 30.0
  max_trajectories_per_task: 50
  inner_min_width: 0.2       # G̃_k: half-widths halved on axes wider than 0.2 m (ours in the default: 0.15, quartered)
  inner_scale: 0.5
curate:
  entries:                   # Section "Evaluation procedure": 60 / 99 / 56 entries, 10 initial states each
    seen: 60
    unseen_parameter: 99
    unseen_structure: 56
    initial_states: 10
eval:
  actions_per_query: 40      # Section "Evaluation procedure": 40 actions executed before re-querying
  noise_scale: 1.0           # ε ~ N(0, I), the flow-matching prior as trained (ours in the default: 0.5)
policy:                      # LoRA as the paper (on our small model; the paper adapts a 2B VLM)
  lora_prefix_rank: 16
  lora_expert_rank: 32
