# Overlay on params.yaml: the default run plus STL-SFT -> Logic-VLA trained at two more training seeds (issue 15).
# A replica <method>_seed<k> has its method's settings under another key, so its training seed (derived from the
# key) differs and nothing else does; it is evaluated on the same entries, initial states and seeds, and the
# report compares each Logic-VLA replica with the STL-SFT replica it starts from. `lvla seeds stl_sft logic_vla`
# prints the replicas side by side (reports/sweeps/seeds.md). Each replica keeps its method's steps (400 + 200 since
# issue 31's budget; the test in tests/test_config.py holds them equal); about 27 min per pair at the earlier 2000 + 1000.
train:
  methods:
    stl_sft_seed2:
      {objective: flow_matching, data: d_plus, init: base, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 400, smooth_weight: 0.0, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/models/stl_encoder.pt, data_artifact: artifacts/curate/demos.parquet,
       optim: {}}
    logic_vla_seed2:
      {objective: ipo, data: pairs, init: stl_sft_seed2, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 200, smooth_weight: 0.0, init_artifact: artifacts/models/stl_sft_seed2.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/curate/pairs.parquet,
       optim: {lr: 3.0e-5, window_gap: 1.0}}
    stl_sft_seed3:
      {objective: flow_matching, data: d_plus, init: base, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 400, smooth_weight: 0.0, init_artifact: artifacts/models/base.pt,
       encoder_artifact: artifacts/models/stl_encoder.pt, data_artifact: artifacts/curate/demos.parquet,
       optim: {}}
    logic_vla_seed3:
      {objective: ipo, data: pairs, init: stl_sft_seed3, spec_input: graph, spec_location: prefix,
       encoder: pretrained, steps: 200, smooth_weight: 0.0, init_artifact: artifacts/models/stl_sft_seed3.pt,
       encoder_artifact: artifacts/crate/trajectories.parquet, data_artifact: artifacts/curate/pairs.parquet,
       optim: {lr: 3.0e-5, window_gap: 1.0}}
report:
  comparisons:               # the default's three, then each replica pair
    - [logic_vla, stl_sft]
    - [logic_vla, base]
    - [stl_sft, sft_random_encoder]
    - [logic_vla_seed2, stl_sft_seed2]
    - [logic_vla_seed3, stl_sft_seed3]
