"""Logic-conditioned supervision (Section "Logic-Conditioned Supervision Construction", Appendix "Data Curation").

rollouts + ρ → comparable groups C_k → Q_0 = C × Φ_train → F (informative combinations) → G (matched
pairs) → formula-groups, D⁺, P, S_pre, and the evaluation entries of the three splits.
"""
