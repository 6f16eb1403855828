crate:
  branches:
    per_trajectory: 2
curate:
  prefer_sibling_splits: true
