"""Offline robust semantics ρ(s, φ) of every bank formula on every demonstration (stage ``monitor``).

Every trajectory is evaluated over the same episode of ``episode_steps`` samples. CRATE flights
end at rest inside their last target, so a shorter flight is extended by holding its final state
(the drone hovers where it arrived); ``formulas.max_horizon + 1 <= episode_steps`` (checked by the
params schema) so no bank formula ever reads past the episode.
"""
