"""`lvla bench eval` on a small policy: the parts add up to at most the whole, the timers come off again."""

from __future__ import annotations

from lvla.bench.evaluation import PARTS, bench_eval, report
from tests.evaluate.test_rollout import SETTINGS, _entry, setup  # noqa: F401 (the module fixture)
from tests.sim.scenes import one_box


def test_the_parts_of_a_warehouses_evaluation(setup):  # noqa: F811
    policy, processor, xml = setup
    entries = [_entry(1, 2), _entry(2, 1)]
    r = bench_eval(policy, processor, xml, one_box(), entries, SETTINGS)
    assert r["rollouts"] == 3 and r["queries"] == -(-SETTINGS.episode_steps // SETTINGS.actions_per_query)
    assert all(r[p] > 0 for p in PARTS) and sum(r[p] for p in PARTS) <= r["total"]
    assert "sample_actions" not in vars(policy) and "observations" not in vars(processor)  # timers removed
    text = report("small", r, per_method_rollouts=30, swapped=True)
    assert "render both cameras" in text and "30 rollouts x 2" in text
