render:
  resolution: 32
