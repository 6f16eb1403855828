policy:
  spec_monitor: true
