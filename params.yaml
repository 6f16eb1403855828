# lvla pipeline parameters (default profile: sized for a 2-core CPU).
# Validated by src/lvla/config.py (`lvla params check`); profiles/*.yaml are overlays on this file.
# Units: metres, seconds; STL time bounds and horizons are steps at 10 Hz.

seed: 0                      # global seed; every stage derives per-item seeds from (seed, stage, item id)
rate_hz: 10                  # control and sample rate: trajectories and STL bounds are in its steps

orchestration:               # how fan-out runs inside a stage; changes no result (in no stage's DVC params)
  runner: processes          # threads | processes | dask
  workers: 2
  dask_address: null         # scheduler address for runner: dask (null starts a local cluster)

tracking:                    # MLflow; changes no result
  uri: sqlite:///mlflow.db   # relative sqlite paths resolve against the project root
  experiment: lvla
  enabled: true

stl:
  signals: [x, y, z]         # signal vocabulary G of the predicates: the drone position

formulas:                    # stage `formulas`: the candidate bank Φ and the evaluation formula sets
  held_out_structures: 3     # structures reserved for the Unseen Structure split
  per_structure:
    train: 40                # bank Φ: formulas per training structure (87 x 40 = 3480)
    unseen_parameter: 2      # fresh parameters on every training structure
    unseen_structure: 20     # formulas per held-out structure
  max_horizon: 200           # largest formula length H^φ (steps); monitor episodes must cover it
  min_window: 5              # shortest temporal interval b - a + 1 (steps)
  threshold_decimals: 2
  thresholds:                # predicate thresholds c are drawn uniformly in these ranges (m)
    x: [0.5, 9.5]
    y: [0.5, 7.5]
    z: [0.2, 3.0]
  max_attempts: 50           # redraws per formula to keep every formula distinct

scenes:                      # stage `scenes`: randomized warehouses and their six NL tasks
  n_envs: 10
  workspace: [10.0, 8.0, 3.2]   # room W x D x H (m)
  n_shelves: [2, 4]          # inclusive ranges of assets per warehouse
  n_crates: [3, 6]
  n_pallets: [1, 3]
  n_tables: [1, 2]
  n_targets: [6, 10]         # targets per warehouse, the start pad included
  start_half: [0.2, 0.2, 0.1]   # half-widths of the start region S (m)
  target_half: [0.3, 0.3, 0.25] # half-widths of a target box, sized for a Mavic 2 Pro (m)
  clearance: 0.32            # S and targets keep this from obstacles and walls (>= crate.margin)
  grid_step: 0.25            # solvability-check resolution (m)
  max_resamples: 100
  min_gap: 0.9               # aisle between obstacles (m)
  min_target_separation: 1.0 # between target centres (m)

crate:                       # stage `crate`: CRATE certified demonstrations (paper values in profiles/paper.yaml)
  margin: 0.32               # m: roadmap clearance (> clearance)
  clearance: 0.27            # δ: corridor clearance from obstacles and walls (m)
  grid_step: 0.4             # roadmap grid (m)
  connect_radius: 0.7        # r_c (m)
  n_routes: 3                # n_r alternative routes
  route_penalty: 20.0        # β
  growth_step: 0.25          # corridor growth per face and round (m)
  max_box_extent: 4.0        # largest corridor box edge (m)
  timings_per_route: 4       # distinct T per route: one QP factorization each
  draws_per_timing: 3        # attractor + start draws per timing
  sigma: 0.1                 # σ: attractor spread (box half-widths)
  attractor_weight: 8.0      # λ
  duration_range: [7.0, 15.0]   # [T_lo, T_hi] (s)
  t_max: 30.0                # T_max (s)
  degree: 5                  # d
  v_max: 5.0                 # m/s per axis
  a_max: 10.0                # m/s² per axis
  dirichlet_kappa: null      # κ for w ~ Dir(κ ℓ̄); null: w_q = ℓ_q
  max_trajectories_per_task: 20
  shared_starts: null        # ours: the draws of a task fly from this many fixed starts, so rollouts of one start share
                             # their first observation and only φ tells their first chunks apart (null: one start each)
  inner_min_width: 0.15      # ours: m: the inner target box G̃_k, where an arrival must land, scales the half-widths of
                             # axes wider than this (the paper: 0.2, which leaves the 0.2 m-thick start pad whole)
  inner_scale: 0.25          # ours: G̃_k's half-widths on those axes, a fraction of the target's (the paper: 0.5); chosen
                             # on Seen with the base: NL task 74.5 -> 88.3 % over 384 rollouts
                             # (reports/sweeps/base_budget.md, "Where the base misses")
  solver:
    box_margin: 0.005        # m: boxes shrunk inside the solver so solutions meet the real bounds exactly
    limit_margin: 0.001      # v_max, a_max scaled by 1 - this inside the solver

sim:                         # the closed-loop simulator (used by render's heading rule and by eval)
  mode: kinematic            # kinematic (position updates) | dynamic (PD-driven free body)
  sigma_w: 0.01              # m: std of the disturbance w_t per step and axis
  v_max: 5.0                 # m/s per axis
  kp: 64.0                   # dynamic mode gains (1/s², 1/s)
  kd: 16.0
  thrust_to_weight: 2.0
  physics_dt: 0.005          # s
  heading_smoothing: 0.5     # the heading turns this fraction towards the travel direction per step
  max_substep: 0.05          # m: collision checks along a kinematic step

render:                      # stage `render`: egocentric + room-view frames of every demonstration
  resolution: 32             # px, square (ours, issue 31: 64 px cost a step 1.67x more for no measured skill at
                             # lr 2e-3; reports/sweeps/base_budget.md)
  stride: 10                 # a frame pair every 10 steps (1 s) of a flight
  hover_stride: 30           # and every 30 steps of its hover phase, to the episode's end (monitor.episode_steps)
  shard_size: 50             # trajectories per output file

monitor:                     # stage `monitor`: ρ(s, φ) for every trajectory and bank formula
  backend: vectorized        # vectorized | rtamt (the reference; orders of magnitude slower)
  episode_steps: 301         # samples per trajectory (30 s); shorter flights hold their final rest state
  rtamt_check_pairs: 200     # random pairs re-evaluated with rtamt; any |diff| > 1e-9 fails the stage

curate:                      # stage `curate`: formula-groups, D+, P, S_pre, evaluation entries (rules: lvla.curate.rules)
  start_cells: [2, 2, 1]     # neighbourhood rule: the start region S cut into this grid of cells
  min_group_size: 2          # rollouts per comparable group
  eps_sat: 0.05              # ε⁺ (m): clearly satisfying is ρ >= ε⁺
  eps_viol: 0.05             # ε⁻ (m): clearly violating is ρ <= -ε⁻
  min_satisfying: 1          # F: |C⁺| >= this
  min_violating: 1           # F: |C⁻| >= this
  sat_fraction: [0.1, 0.9]   # F: satisfied fraction of the group
  max_ambiguous_fraction: 0.5   # F: at most this fraction with -ε⁻ < ρ < ε⁺
  max_formulas_per_group: 6  # F: seeded subset per group
  max_start_distance: 0.3    # G: m between the initial states of a pair
  max_pairs_per_positive: 2  # G: nearest admissible violators per satisfying rollout
  window_stride: 10          # action-window starts W_i (a multiple of render.stride)
  window_horizon: null       # ours: W_i only at steps <= this, where φ decides (null: the whole flight, the paper)
  pretrain:
    pairs: 20000             # S_pre, balanced satisfied / violated, training formulas only
    validation_fraction: 0.1
    unseen_parameter_pairs: 2000   # evaluation-only pairs on Unseen Parameter formulas
  entries:                   # 24 / 40 / 40 entries (24 / 40 / 24 from issue 15 to issue 31's run of 6c364dd, whose 72 Unseen
    seen: 24                 # Structure rollouts gave Logic-VLA - STL-SFT a paired half-width of 9.7 > 8); x 3 initial
    unseen_parameter: 40     # states since issue 31's budget (was 5); a split's first entries do not change when its
    unseen_structure: 40     # count is raised
    initial_states: 3        # closed-loop rollouts per entry (5 gave paired half-widths about 6 points; 3: about 8)
    max_sat_fraction: 0.9    # entries whose formula most demonstrations satisfy are trivial

encoder:                     # the STL syntax-graph encoder E_STL
  architecture:              # read by pretrain_encoder and by every train@<method> (the policy embeds it)
    width: 64                # GCN width
    layers: 3                # GCNConv rounds, child -> parent
    out_dim: 64              # E_STL(φ) dimension
    time_scale: 100.0        # temporal bounds divided by this (steps)
    threshold_scale: 5.0     # thresholds divided by this (m)
  pretrain:                  # stage `pretrain_encoder` only: robust-semantics pre-training on S_pre
    traj_width: 64           # E_traj (discarded after pre-training)
    head_width: 128          # g_ψ (discarded after pre-training)
    epochs: 8
    batch_size: 256
    lr: 0.001
    weight_decay: 0.0001
    huber_delta: 1.0         # δ
    rho_scale: 1.0           # c in tanh(ρ / c) (m)

policy:                      # the π0.5-shaped policy; frames at render.resolution
  width: 128
  expert_width: 128
  layers: 3
  heads: 4
  head_dim: 32
  mlp_ratio: 4
  chunk: 40                  # K actions per query
  actions_per_token: 4       # ours: an expert token denoises 4 consecutive actions, 10 tokens for K = 40 (π0: 1 each);
                             # sampling reruns the expert every Euler step, so its token count sets the query's cost
  inference_steps: 5         # Euler steps from t = 1 to 0 (ours, for the budget: π0 uses 10)
  use_state: true
  use_time: true             # the episode step is part of the state: progress through the task, and STL's clock
  scene_input: referenced    # assets: one token per asset of the scene description (kind, colour, box), a stand-in
                             # for the VLM's grounding; referenced: also marked with the rank of its mention in the
                             # instruction; none: pixels and words only (lvla.models.scene)
  spec_input: graph          # graph | text | none (each method overrides it)
  spec_location: prefix      # prefix | action_expert
  n_spec: 4                  # N_spec specification tokens
  max_instruction_tokens: 32
  max_formula_tokens: 160
  lora_prefix_rank: 0        # 0 = full fine-tuning (the paper uses 16 / 32 on a 2B model)
  lora_prefix_alpha: 16.0
  lora_expert_rank: 0
  lora_expert_alpha: 32.0

train:                       # stages train@<method> (lvla.train.methods): one DVC foreach over `methods`
  common:                    # every method's optimisation
    batch_size: 32
    lr: 0.0003
    warmup: 50
    weight_decay: 0.0001
    grad_clip: 1.0
    save_every: 200          # resumable state every this many steps
    log_every: 10
    state_noise: 0.05        # m: observed positions displaced in flow matching, so the chunks learn recoveries
    ema_decay: 0.999         # the checkpoint holds the moving average of the weights (warm-up 1+t/10+t)
    snapshots: 5             # copies of the weights every 20 % of training (`lvla diagnose curve`)
    precision: fp32          # fp32 | bf16 autocast (`lvla bench policy` prints both)
    spec_projection_init: random   # ours: random | zero: the fresh W_p of Z_φ on the STL-blind base (zero: one
                             # constant token at every training seed)
  objectives:                # per objective: train@<method> depends only on its method's objective
    flow_matching:
      noise_draws: 1         # ours: flow draws (ε, t) per context on one prefix encoding (openpi: 1)
      shared_starts: 0       # ours: at τ = 0 a D⁺ chunk also labels this many nearest starts of its group (0: off, the paper)
      shared_weight: 1       # ours: each shared-start sample enters the draw this many times
      shared_gap: null       # ours: m: shared labels also at later window starts where two rollouts are this close (null: τ = 0 only)
      shared_merge: null     # ours: shared labels merge onto their own rollout's path over this many actions (null: never)
      spec_dropout: 0.0      # ours: share of rows trained with φ left out, for classifier-free guidance (eval.guidance)
      swap_weight: 0.0       # ours: λ_swap: flow matching also asks [m − (ℓ(a | o, φ̃) − ℓ(a | o, φ))]_+ of each D⁺ chunk, φ̃ a formula
                             # of its group its rollout does not satisfy, so only φ makes the margin (0: off, the paper)
      swap_margin: 0.02      # ours: m, in flow-matching loss units (the D⁺ flow loss is about 0.1)
    smooth:
      beta: 10.0             # inverse temperature of the smooth robustness ρ̃
    ipo:
      beta: 20.0             # β
      margin: 1.0            # c
      delta: 1.0             # δ'
      anchor_weight: 1.0     # λ
      windows: 4             # |W_i| windows per pair
      window_gap: null       # m: W_i only at steps where ||p- - p+|| <= this (null: any flight step)
      window_horizon: null   # ours: W_i only at steps <= this, where φ decides (null: any flight step, the paper)
      reversed_windows: 0    # ours: windows per pair judged in the violating rollout's context o⁻, where the context
                             # favours a⁻ and only φ can prefer a⁺ (0: all |W_i| in o⁺, the paper)
      reversed_gap: null     # ours: m: reversed windows only where ||p+ - p-|| <= this, where the two contexts
                             # coincide (null: window_gap)
      flight_weight: 0.0     # ours: weight of flow matching on the satisfying rollouts' whole flights beside IPO (0: the
                             # paper); IPO's β-scaled gradient is ~50x flow matching's, so 1 is invisible and 50 holds
                             # the flight (reports/sweeps/formula_levers.md, "Third sitting")
      formula_weight: 0.0    # ours: weight of IPO between one context's own chunk a⁺ under φ and under a formula φ̃ that p⁺
                             # violates (same noise and time), so only φ makes that margin (0: the paper)
      pairs_per_step: 8
      validation_pairs: 0.1  # fraction of P held out for the Δ > 0 check
  methods:                   # *_artifact: the files a method starts from and trains on, its DVC deps (checked against
                             # init / encoder / data: the base trains on D and so never depends on curate);
                             # optim: the method's own values for keys of train.common or of its objective's section (only its stage reruns)
    # The STL-blind base in two phases on the same demonstrations D (reports/sweeps/base.md): from scratch at a
    # large step and batch, then a second cosine cycle at train.common's lr and batch, where the first has flattened
    base_scratch:
      {objective: flow_matching, data: demonstrations, init: null, spec_input: none, spec_location: prefix,
       encoder: pretrained, steps: 7000, smooth_weight: 0.0, init_artifact: artifacts/crate/trajectories.parquet,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/crate/trajectories.parquet,
       optim: {lr: 0.002, batch_size: 64}}   # lr 2e-3 chosen on Seen (reports/sweeps/base_budget.md); 7000 steps: issue 31's
                                             # 150-minute step at 32 px (9000 were chosen on Seen, e6)
    base:
      {objective: flow_matching, data: demonstrations, init: base_scratch, spec_input: none, spec_location: prefix,
       encoder: pretrained, steps: 5000, smooth_weight: 0.0, init_artifact: artifacts/models/base_scratch.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/crate/trajectories.parquet,
       optim: {}}   # 5000 steps, +6.4 min: Seen NL task 88.3 -> 88.8 % over 384 rollouts (74.5 -> 79.7 before the inner
                    # box; reports/sweeps/base_budget.md, "Where the base misses"; 8000 were chosen on Seen, e7)
    # Stage 1 (every SFT-family method, so that each ablation differs from STL-SFT in one factor only): 400 steps for
    # issue 31's budget (2000 were chosen on Seen for stl_sft: NL task 70.0 % at 600 steps, 80.0 % at 2000;
    # reports/sweeps/stl_sft.md). Stage 2: 200 steps (1000 chosen on Seen).
    stl_sft:
      {objective: flow_matching, data: d_plus, init: base, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 400, smooth_weight: 0.0, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/models/stl_encoder.pt, data_artifact: artifacts/curate/demos.parquet,
       optim: {}}
    smooth_1x:
      {objective: smooth, data: d_plus, init: base, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 400, smooth_weight: 0.5, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/models/stl_encoder.pt, data_artifact: artifacts/curate/demos.parquet,
       optim: {lr: 3.0e-5}}   # chosen on Seen among 3e-4 / 1e-4 / 3e-5 (reports/sweeps/smooth.md)
    smooth_2x:                 # as smooth_1x with λ_ρ doubled, nothing else
      {objective: smooth, data: d_plus, init: base, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 400, smooth_weight: 1.0, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/models/stl_encoder.pt, data_artifact: artifacts/curate/demos.parquet,
       optim: {lr: 3.0e-5}}   # chosen on Seen, as smooth_1x's (reports/sweeps/smooth.md)
    logic_vla:
      {objective: ipo, data: pairs, init: stl_sft, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 200, smooth_weight: 0.0, init_artifact: artifacts/models/stl_sft.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/curate/pairs.parquet,
       optim: {lr: 3.0e-5, window_gap: 1.0}}   # Stage 2 chosen on Seen + held-out pairs (reports/sweeps/logic_vla.md;
                                                # 1000 steps: the two-phase base's re-sweep)
    sft_random_encoder:
      {objective: flow_matching, data: d_plus, init: base, spec_input: graph, spec_location: prefix,
       encoder: random, steps: 400, smooth_weight: 0.0, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/curate/demos.parquet,
       optim: {}}
    prompt_sft:
      {objective: flow_matching, data: d_plus, init: base, spec_input: text, spec_location: prefix,
       encoder: pretrained, steps: 400, smooth_weight: 0.0, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/curate/demos.parquet,
       optim: {}}
    prompt_logic_vla:
      {objective: ipo, data: pairs, init: prompt_sft, spec_input: text, spec_location: prefix,
       encoder: pretrained, steps: 200, smooth_weight: 0.0, init_artifact: artifacts/models/prompt_sft.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/curate/pairs.parquet,
       optim: {lr: 3.0e-5, window_gap: 1.0}}
    action_expert_sft:
      {objective: flow_matching, data: d_plus, init: base, spec_input: graph, spec_location: action_expert,
       encoder: pretrained, steps: 400, smooth_weight: 0.0, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/models/stl_encoder.pt, data_artifact: artifacts/curate/demos.parquet,
       optim: {}}
    action_expert_logic_vla:
      {objective: ipo, data: pairs, init: action_expert_sft, spec_input: graph, spec_location: action_expert,
       encoder: pretrained, steps: 200, smooth_weight: 0.0, init_artifact: artifacts/models/action_expert_sft.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/curate/pairs.parquet,
       optim: {lr: 3.0e-5, window_gap: 1.0}}

eval:                        # stages eval@<method>: closed-loop rollouts of every entry x initial state
  actions_per_query: 10      # first actions of each chunk executed at rate_hz before re-querying (<= policy.chunk);
                             # 10 chosen on Seen for base (reports/sweeps/base.md, "Execution horizon"); the paper executes 40
  noise_scale: 0.5          # ours: ε ~ N(0, noise_scale² I) at inference (1: the paper; profiles/paper.yaml). Chosen
                             # on Seen with the base (NL task 69.4 / 75.0 / 84.7 / 77.8 / 81.9 % at 1 / 0.75 / 0.5 /
                             # 0.25 / 0; collisions 5.6 -> 0): most failed tasks were near misses of a target box
                             # (reports/sweeps/formula_levers.md, "Fourth sitting")
  guidance: 1.0              # ours: classifier-free guidance weight w on φ, v_∅ + w (v_φ − v_∅) (1: none, the paper)
  bootstrap_resamples: 2000  # percentile bootstrap of every rate
  confidence: 0.95

report:                      # stage `report`: tables and figures, ours beside the paper's (paper/results.json)
  comparisons:               # paired differences a − b in STL Sat on the same rollouts (with exact McNemar tests)
    - [logic_vla, stl_sft]
    - [logic_vla, base]
    - [stl_sft, sft_random_encoder]   # does the pre-trained encoder matter?
  example_methods: [base, logic_vla]   # drawn over the scene, entries where the second gains most first
  rollout_examples: 3
  selection_entries: 0       # Seen entries that chose a swept setting: none of this build (the sweeps chose on older entries)
