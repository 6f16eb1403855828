curate:
  max_formulas_per_group: 48
