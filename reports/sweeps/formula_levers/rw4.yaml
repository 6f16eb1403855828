train:
  objectives:
    ipo:
      reversed_windows: 4
