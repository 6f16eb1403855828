curate:
  window_horizon: 20
