"""What ``lvla diagnose`` prints: a few lines per diagnostic, the JSON files hold the rest."""

from __future__ import annotations

from collections.abc import Callable

Echo = Callable[[str], None]


def _mean(block: dict, key: str) -> str:
    value = block.get(key, {})
    return f"{value['mean']:.3f}" if isinstance(value, dict) and "mean" in value else "-"


def harness_lines(h: dict) -> list[str]:
    """Per disturbance: replays' task success and collisions, the demonstrations' own success, tracking error."""
    return [
        f"  {sigma}: {v['demonstrations']} demos, NL task {v['nl_task']} %, collision {v['collision']} % "
        f"(hit {v['collided_with']}), demo itself {v['demo_itself_nl_task']} %, max tracking error "
        f"{_mean(v, 'max_tracking_error_m')} m mean, failures by family {v['failed_by_family']}"
        for sigma, v in h.items()
    ]


def openloop_lines(o: dict) -> list[str]:
    """Per phase: chunk error, hold-still baseline, path errors at k = 0/9/39, next-target entries, noise spread."""
    ks = o["k"]
    lines = [f"  {o['frames']} frames of {o['trajectories']} demonstrations; k = {'/'.join(map(str, ks))}"]
    for phase in ("tau0", "flight", "hover"):
        b = o[phase]
        if not b.get("frames"):
            lines.append(f"  {phase}: no frames")
            continue

        def per(name: str, b: dict = b) -> str:
            return "/".join(_mean(b, f"{name}_k{k}_m") for k in ks)

        lines.append(
            f"  {phase} ({b['frames']}): err {per('err')} m, hold still {per('hold_still_err')} m, path own "
            f"{per('path_err_own')} m, path any demo {per('path_err_task')} m; enters next target "
            f"{b['pred_enters_next_target']} % of {b['windows_demo_enters_next_target']} windows; noise "
            f"spread {_mean(b, f'resample_spread_k{ks[-1]}_m')} m"
        )
    return lines


def closed_lines(summary: dict, name: str = "eval") -> list[str]:
    """Per family: rollouts, NL task, first-target reach, stages, closest approach, collisions, commanded speed."""
    lines = []
    for family, b in summary.items():
        if not b.get("rollouts"):
            continue
        stages = [k for k in b if k.startswith("stage_") and "given" not in k]
        closest = b["first_target_min_dist_m"].get("median"), b["first_target_min_step"].get("median")
        hit = (
            f" at step {b['first_collision_step']['median']} (median) with {b['first_collision_with']}"
            if b["first_collision_step"].get("n")
            else ""
        )
        lines.append(
            f"  [{name}] {family} ({b['rollouts']}): NL {b['nl_task']} %, STL sat {b['stl_sat']} %, "
            f"1st reach {b['first_target_reach']}"
            f" %, stages {'/'.join(s[6:] for s in stages)}: {'/'.join(str(b[s]) for s in stages)} %; closest "
            f"to 1st target {closest[0]} m at step {closest[1]} (median); collision {b['collision']} %{hit}; "
            f"cmd speed {_mean(b, 'mean_cmd_speed_mps')} m/s (demos {_mean(b, 'demo_mean_cmd_speed_mps')}), "
            f"after the longest demo's end {_mean(b, 'cmd_speed_after_demo_end_mps')} m/s"
        )
    return lines


def match_line(m: dict) -> str:
    """How the instrumented loop compares with the eval's own rollouts."""
    if not m.get("rollouts"):
        return "  eval@<method> rollouts: none to compare with"
    delta = m["max_abs_trajectory_difference_m"]
    return f"  vs eval@<method>: {m['rollouts']} rollouts, max |Δ trajectory| {delta:.3g} m, outcomes differing " + str(
        m["outcomes_differing"]
    )


def probe_lines(p: dict) -> list[str]:
    """Per intervention: mean |Δ chunk| at k = 39, relative to the noise-only resample spread."""
    k, lines = p["k"], [f"  {p['frames']} frames at tau = 0"]
    for name, b in p.items():
        if not isinstance(b, dict):
            continue
        if b.get("applicable") is False:
            lines.append(f"  {name}: not applicable")
            continue
        extra = (
            f", ends nearer the new first target {b['ends_nearer_new_first_target']} %"
            if ("ends_nearer_new_first_target" in b)
            else ""
        )
        rel = f" ({b['relative_to_noise']} x noise)" if "relative_to_noise" in b else ""
        lines.append(f"  {name}: mean |Δ chunk| k{k} {_mean(b, f'delta_k{k}_m')} m{rel}{extra}")
    return lines


def curve_line(step: int, summary: dict) -> str:
    """One snapshot's headline numbers."""
    a = summary["all"]
    return (
        f"  step {step}: NL {a['nl_task']} %, 1st reach {a['first_target_reach']} %, collision {a['collision']} %,"
        f" cmd speed {_mean(a, 'mean_cmd_speed_mps')} m/s ({a['rollouts']} rollouts)"
    )
