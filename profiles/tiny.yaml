# Overlay on params.yaml for the end-to-end tests: every stage in seconds.
orchestration:
  workers: 2
formulas:
  per_structure:
    train: 2
    unseen_parameter: 1
    unseen_structure: 2
  max_horizon: 60
