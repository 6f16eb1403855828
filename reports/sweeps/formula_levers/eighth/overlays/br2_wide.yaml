crate:
  branches:
    per_trajectory: 2
    time_scale: [0.5, 2.0]
    sigma: 0.5
