"""What post-training's data can teach, measured on the data alone (no trained policy).

* **Preference-pair scale** (Stage 2): for every pair (p⁺, p⁻) of P and every window τ of the satisfying flight,
  the chunks a⁺ and a⁻ both as offsets from p⁺_τ (the shared context ξ_{i,τ}), standardised by the base's
  normaliser (per chunk index k). ``rms`` is the root mean square over (k, axis) in those σ units: a chunk of
  the demonstrations has rms ≈ 1; a⁻ far above that is outside anything the policy was trained on, and its
  flow-matching loss ℓ⁻ (and its gradient) dwarfs ℓ⁺. ``gap`` is ‖p⁻_τ − p⁺_τ‖ in metres.
* **Formula information in D⁺** (STL-SFT): D⁺ labels each satisfying rollout's chunks with every formula it
  satisfies, so φ can change the label only by changing *which* rollouts of a context are labels. Per context
  (comparable group g, step τ) the chunk offsets' variance splits into a between-formula part (the means per φ
  around the context mean) and the rest; R² = between / total is the share of the label a policy could
  predict from φ. With few rollouts per formula R² is biased upwards, so it is printed beside the same
  statistic with the formulas shuffled within each context (seeded): the gap between them is the information.
  It is also given at τ = 0 alone, where a group's rollouts start alike and only φ can say which to follow.
* **φ-contrast in D⁺**: how many (group, φ) combinations the formula's meaning must be learnt from, and in how
  many groups each formula labels rollouts.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from lvla.models.processor import Normalizer
from lvla.seeds import rng_for

QUANTILES = (0.5, 0.9, 0.99)
WINDOW_GAPS = (0.25, 0.5, 1.0, 2.0)  # m: candidate limits on ‖p⁻_τ − p⁺_τ‖ for the windows W_i


def standardised_rms(chunks: np.ndarray, origins: np.ndarray, normalizer: Normalizer) -> np.ndarray:
    """(B,): RMS over (k, axis) of the chunks (B, K, 3) as the policy is trained on them: offsets from
    ``origins`` (B, 3), standardised by ``normalizer``."""
    z = normalizer.actions(chunks, origins).double().numpy()
    return np.sqrt((z**2).mean(axis=(1, 2)))


def pair_scale(
    pairs: Iterable[tuple[int, int]],
    flight_steps: Mapping[int, Sequence[int]],
    position_at,
    chunk_at,
    normalizer: Normalizer,
) -> dict[str, np.ndarray]:
    """Per (pair, window τ): rms of a⁺ and of a⁻ (both offsets from p⁺_τ, in σ units) and ‖p⁻_τ − p⁺_τ‖ (m).

    ``position_at(traj, step)`` (3,) and ``chunk_at(traj, step)`` (K, 3) are the demonstrations' (held past
    their end), ``flight_steps[traj]`` the satisfying rollout's window candidates W_i.
    """
    pos, neg, origin, other, index = [], [], [], [], []
    for i, (p, n) in enumerate(pairs):
        for step in flight_steps[p]:
            pos.append(chunk_at(p, step)), neg.append(chunk_at(n, step))
            origin.append(position_at(p, step)), other.append(position_at(n, step)), index.append(i)
    pos, neg, origin, other = (np.asarray(a, dtype=float) for a in (pos, neg, origin, other))
    return {
        "rms_pos": standardised_rms(pos, origin, normalizer),
        "rms_neg": standardised_rms(neg, origin, normalizer),
        "gap": np.linalg.norm(other - origin, axis=1),
        "pair": np.asarray(index, dtype=int),
    }


def within_gap(gap: np.ndarray, pair: np.ndarray, max_gap: float) -> np.ndarray:
    """(W,) bool: the W_i candidates a limit ``max_gap`` on ‖p⁻_τ − p⁺_τ‖ leaves: the windows within it, or a
    pair's closest window if none is (so every pair keeps one)."""
    keep = gap <= max_gap
    for i in np.unique(pair[~keep]):
        rows = np.flatnonzero(pair == i)
        if not keep[rows].any():
            keep[rows[np.argmin(gap[rows])]] = True
    return keep


def gap_table(scale: Mapping[str, np.ndarray], gaps: Sequence[float]) -> list[dict[str, float]]:
    """Per limit G: the share of windows kept, the share of pairs with a window within G, and a⁻'s scale
    on the kept windows (what Stage 2 would be trained on)."""
    rows = []
    for g in gaps:
        keep = within_gap(scale["gap"], scale["pair"], g)
        near = np.unique(scale["pair"][scale["gap"] <= g])
        neg = scale["rms_neg"][keep]
        pairs = len(near) / len(np.unique(scale["pair"]))
        rows.append(
            {
                "window_gap": g,
                "windows_kept": float(keep.mean()),
                "pairs_within": pairs,
                "neg_q50": float(np.median(neg)),
                "neg_q99": float(np.quantile(neg, 0.99)),
                "neg_beyond_5_sigma": float((neg > 5).mean()),
            }
        )
    return rows


Sample = tuple[tuple[int, int], int, np.ndarray]  # (context (group, step), formula id, offset chunk (K, 3))


def formula_r2(samples: Sequence[Sample]) -> tuple[float, int]:
    """R² of the formula in the labels: Σ_c Σ_φ n_cφ ‖ā_cφ − ā_c‖² / Σ_c Σ_i ‖a_i − ā_c‖² over contexts c with
    at least two formulas. Returns (R², number of contexts counted); contexts without spread count for neither
    sum."""
    by_context: dict[tuple[int, int], list[tuple[int, np.ndarray]]] = {}
    for context, formula, chunk in samples:
        by_context.setdefault(context, []).append((formula, np.asarray(chunk, dtype=float).ravel()))
    between = total = 0.0
    counted = 0
    for rows in by_context.values():
        formulas = np.array([f for f, _ in rows])
        if len(set(formulas.tolist())) < 2:
            continue
        x = np.stack([c for _, c in rows])
        centre = x.mean(axis=0)
        spread = float(((x - centre) ** 2).sum())
        if spread == 0.0:
            continue
        for f in set(formulas.tolist()):
            part = x[formulas == f]
            between += len(part) * float(((part.mean(axis=0) - centre) ** 2).sum())
        total += spread
        counted += 1
    return (between / total if total else float("nan")), counted


def shuffled_within_contexts(samples: Sequence[Sample], seed: int) -> list[Sample]:
    """``samples`` with the formula labels permuted within each context (the no-information baseline of R²)."""
    out = list(samples)
    by_context: dict[tuple[int, int], list[int]] = {}
    for i, (context, _, _) in enumerate(samples):
        by_context.setdefault(context, []).append(i)
    for context, rows in sorted(by_context.items()):
        labels = [samples[i][1] for i in rows]
        perm = rng_for(seed, "diagnose", "shuffle", *context).permutation(len(rows))
        for i, j in zip(rows, perm, strict=True):
            out[i] = (samples[i][0], labels[int(j)], samples[i][2])
    return out


def quantiles(values: np.ndarray) -> dict[str, float]:
    """Median, 90th and 99th percentiles and the maximum."""
    values = np.asarray(values, dtype=float)
    out = {f"q{int(q * 100)}": float(np.quantile(values, q)) for q in QUANTILES}
    return out | {"max": float(values.max())}


def d_plus_samples(rows: Iterable[Mapping], offset_at) -> list[Sample]:
    """One sample per D⁺ row and window start; its context is one comparable group at one step (the same start
    neighbourhood, task and time: what the policy is shown)."""
    return [
        ((int(r["group_id"]), int(s)), int(r["formula_id"]), offset_at(int(r["traj_id"]), int(s)))
        for r in rows
        for s in r["window_starts"]
    ]


def at_step(samples: Sequence[Sample], step: int) -> list[Sample]:
    """The samples of window start ``step`` (τ = 0: where a group's rollouts are observed alike, so only φ
    can tell the policy which of them to follow)."""
    return [x for x in samples if x[0][1] == step]


def formula_coverage(d_plus: Sequence[Mapping]) -> dict[str, float]:
    """How much φ-contrast D⁺ holds: its comparable groups, formulas and (group, φ) combinations, and in how
    many groups each formula is a label (a formula seen in one group teaches its meaning by one contrast)."""
    per_formula: dict[int, set[int]] = {}
    for r in d_plus:
        per_formula.setdefault(int(r["formula_id"]), set()).add(int(r["group_id"]))
    groups = [len(g) for g in per_formula.values()]
    return {
        "groups": len({int(r["group_id"]) for r in d_plus}),
        "formulas": len(per_formula),
        "combinations": int(sum(groups)),
        "groups_per_formula_median": float(np.median(groups)) if groups else 0.0,
        "groups_per_formula_max": int(max(groups, default=0)),
    }


def reversed_fraction(pairs: Sequence[tuple[int, int]]) -> float:
    """The fraction of pairs (a ≻ b) whose reverse (b ≻ a) is also in P, necessarily under another formula: the
    preferences that only φ can decide. Each direction is scored in its own preferred rollout's context, so the two
    contexts coincide only where the rollouts are still together (near τ = 0)."""
    present = set(pairs)
    return float(np.mean([(b, a) in present for a, b in pairs])) if pairs else 0.0


def _information(samples: Sequence[Sample], seed: int) -> dict:
    r2, contexts = formula_r2(samples)
    shuffled, _ = formula_r2(shuffled_within_contexts(samples, seed))
    return {"samples": len(samples), "contexts": contexts, "formula_r2": r2, "shuffled_r2": shuffled}


def supervision(
    pairs: Sequence[tuple[int, int]],
    d_plus: Sequence[Mapping],
    positions: Mapping[int, np.ndarray],
    stride: int,
    chunk: int,
    normalizer: Normalizer,
    seed: int,
) -> dict:
    """Both measurements on the curated data: pair scale over every (pair, flight step at ``stride``), and the
    formula's R² in D⁺ beside its shuffled baseline."""
    from lvla.sim.episode import held

    position_at = lambda t, s: held(positions[t], 1, start=s)[0]  # noqa: E731
    chunk_at = lambda t, s: held(positions[t], chunk, start=s + 1)  # noqa: E731
    flight = {t: list(range(0, len(p), stride)) for t, p in positions.items()}  # render's flight frames
    scale = pair_scale(pairs, flight, position_at, chunk_at, normalizer)
    samples = d_plus_samples(d_plus, lambda t, s: chunk_at(t, s) - position_at(t, s))
    return {
        "pairs": len(pairs),
        "reversed": reversed_fraction(pairs),
        "windows": len(scale["gap"]),
        **{k: quantiles(scale[k]) for k in ("rms_pos", "rms_neg", "gap")},
        "neg_beyond_5_sigma": float((scale["rms_neg"] > 5).mean()),
        "by_window_gap": gap_table(scale, WINDOW_GAPS),
        "d_plus": _information(samples, seed)
        | {"tau0": _information(at_step(samples, 0), seed)}
        | formula_coverage(d_plus),
    }


def supervision_lines(s: dict) -> list[str]:
    """The printout of :func:`supervision`."""
    q = lambda d: f"median {d['q50']:.2f}, q90 {d['q90']:.2f}, q99 {d['q99']:.2f}, max {d['max']:.2f}"  # noqa: E731
    d = s["d_plus"]
    return [
        f"preference pairs P: {s['pairs']} pairs, {s['windows']} (pair, window) chunks",
        f"  reversed under another formula (b ≻ a | φ' beside a ≻ b | φ): {100 * s['reversed']:.1f}% of pairs",
        f"  a⁺ rms (σ units, offset from p⁺_τ): {q(s['rms_pos'])}",
        f"  a⁻ rms (σ units, offset from p⁺_τ): {q(s['rms_neg'])}; beyond 5σ: {100 * s['neg_beyond_5_sigma']:.1f}%",
        f"  ‖p⁻_τ − p⁺_τ‖ (m): {q(s['gap'])}",
        *(
            f"  window_gap {r['window_gap']:g} m: {100 * r['windows_kept']:.1f}% of windows kept, "
            f"{100 * r['pairs_within']:.1f}% of pairs with one within; a⁻ rms median {r['neg_q50']:.2f}, "
            f"q99 {r['neg_q99']:.2f}, beyond 5σ {100 * r['neg_beyond_5_sigma']:.1f}%"
            for r in s["by_window_gap"]
        ),
        f"D⁺: {d['samples']} (rollout, formula, window) samples, {d['contexts']} contexts with ≥ 2 formulas",
        f"  formula R² of the chunk labels: {d['formula_r2']:.3f} (formulas shuffled within contexts: "
        f"{d['shuffled_r2']:.3f})",
        f"  at τ = 0 only ({d['tau0']['samples']} samples, {d['tau0']['contexts']} contexts): "
        f"{d['tau0']['formula_r2']:.3f} (shuffled: {d['tau0']['shuffled_r2']:.3f})",
        f"  φ-contrast: {d['groups']} comparable groups, {d['formulas']} formulas, {d['combinations']} (group, φ) "
        f"combinations; groups per formula median {d['groups_per_formula_median']:g}, "
        f"max {d['groups_per_formula_max']}",
    ]
