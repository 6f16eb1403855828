"""Diagnostics of a trained policy, measurement only: ``lvla diagnose policy <method>`` and ``lvla diagnose curve``.

* :mod:`.settings`: what a diagnosis runs with (the eval's settings, seeds) and the counterfactual variants;
* :mod:`.geometry`, :mod:`.summary`: boxes, visits and path distances; statistics, JSON and progress bars;
* :mod:`.inputs`: the artifacts a diagnosis reads (scenes, demonstrations, entries, MJCF, checkpoints);
* :mod:`.tracing`: the eval's simulator, also naming what the drone touched;
* :mod:`.harness`: demonstrations' own commands replayed through the closed-loop simulator;
* :mod:`.sampling`, :mod:`.openloop`: chunks sampled on demonstration frames, and their errors;
* :mod:`.closedloop`, :mod:`.outcomes`: the eval's rollouts, instrumented, and their metrics by task family;
* :mod:`.probe`: grounding probes at τ = 0 (images, scene, instructions swapped);
* :mod:`.curve`: the closed-loop metrics of every training snapshot, logged at their steps;
* :mod:`.run`, :mod:`.printout`: the two commands' orchestration and what they print.

:mod:`.crate` (``lvla diagnose crate``) measures the data instead: the outcome and KKT residual of every CRATE
solve, and how far two crate outputs lie apart.
"""
