"""CRATE: Certified Randomized Trajectory Ensembles (Appendix CRATE of the paper).

roadmap (grid over obstacles inflated by m) → up to n_r penalized alternative routes → safe flight
corridors (boxes δ-clear of every obstacle) → per-axis Bézier QPs with random attractors, solved
exactly (dual active set), one factorization per route timing → trajectories checked against the five
admissibility conditions. :func:`generate` runs it over many instances with the fan-out helpers.
"""
