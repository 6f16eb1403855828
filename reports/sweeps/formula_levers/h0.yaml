curate:
  window_horizon: 0
