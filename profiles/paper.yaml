# Overlay on params.yaml at the paper's scale (a GPU machine; see README).
formulas:
  per_structure:
    train: 60
    unseen_parameter: 2
    unseen_structure: 20
