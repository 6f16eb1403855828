crate:
  branches:
    per_trajectory: 2
