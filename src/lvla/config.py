"""One typed schema for params.yaml (and the profile overlays in profiles/).

Every number that changes a result lives in params.yaml and is validated here once. A bad
file raises :class:`ParamsError` whose message names every offending dotted key and what
is allowed there. Sections are named like the stages that read them (``formulas``,
``monitor``, ...); ``seed`` and ``stl`` are shared by several stages, and
``orchestration`` / ``tracking`` change no result, so no stage lists them as a DVC param.
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from lvla.errors import ParamsError
from lvla.stl.templates import N_SELF_MIRROR_STRUCTURES

_RELATIVE_KEY = re.compile(r"([A-Za-z_][A-Za-z0-9_.]*): ")


class ParamsSection(BaseModel):
    """Base of every section: unknown keys are errors, values are immutable once loaded."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class OrchestrationParams(ParamsSection):
    """How fan-out inside a stage runs. Changes no result, so it is in no stage's DVC params."""

    runner: Literal["threads", "processes", "dask"]  # Prefect task runner
    workers: int = Field(ge=1, le=256)  # parallel tasks (threads, processes) inside one stage
    dask_address: str | None  # scheduler address for runner=dask; None starts a local cluster

    @model_validator(mode="after")
    def _dask_address_only_for_dask(self) -> OrchestrationParams:
        if self.dask_address is not None and self.runner != "dask":
            raise ValueError("dask_address: set, but runner is not 'dask'; set runner: dask or remove dask_address")
        return self


class TrackingParams(ParamsSection):
    """Where MLflow records runs. Changes no result."""

    uri: str  # relative sqlite paths are resolved against the project root
    experiment: str = Field(min_length=1)
    enabled: bool  # false: stages use the null tracker


class StlParams(ParamsSection):
    """The signal vocabulary G = {g_1..g_M} of STL predicates, in trajectory column order."""

    signals: tuple[str, ...]

    @field_validator("signals")
    @classmethod
    def _valid_signals(cls, signals: tuple[str, ...]) -> tuple[str, ...]:
        from lvla.stl.parser import check_signal_name

        if not signals:
            raise ValueError("at least one signal is needed")
        if len(set(signals)) != len(signals):
            raise ValueError(f"signal names must be distinct, got {list(signals)}")
        for name in signals:
            check_signal_name(name)
        return signals


class PerStructureParams(ParamsSection):
    """Formulas sampled per structural template for each split of the bank."""

    train: int = Field(ge=1)  # bank Φ used for supervision (training structures)
    unseen_parameter: int = Field(ge=1)  # fresh parameters on training structures
    unseen_structure: int = Field(ge=1)  # formulas of the held-out structures


class FormulasParams(ParamsSection):
    """The candidate formula bank Φ and the evaluation formula sets (stage ``formulas``)."""

    # Structures of the Unseen Structure split, drawn from the self-mirror ones (see lvla.stl.templates).
    held_out_structures: int = Field(ge=1, le=N_SELF_MIRROR_STRUCTURES)
    per_structure: PerStructureParams
    max_horizon: int = Field(ge=1)  # largest formula length H^φ in steps (10 Hz)
    min_window: int = Field(ge=1)  # shortest temporal interval b - a + 1, in steps
    threshold_decimals: int = Field(ge=0, le=6)  # thresholds are rounded so the text is exact
    thresholds: dict[str, tuple[float, float]]  # per-signal range [lo, hi] of predicate thresholds c (m)
    max_attempts: int = Field(ge=1)  # redraws per formula before the sampler gives up on distinctness

    @field_validator("thresholds")
    @classmethod
    def _ranges_ordered(cls, ranges: dict[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
        for name, (lo, hi) in ranges.items():
            if not lo < hi:
                raise ValueError(f"{name}: the range must have lo < hi, got [{lo}, {hi}]")
        return ranges

    @model_validator(mode="after")
    def _window_fits_horizon(self) -> FormulasParams:
        # The deepest template nests three temporal operators, each needing min_window steps.
        if 3 * self.min_window > self.max_horizon + 3:
            raise ValueError(
                f"min_window: {self.min_window} is too long for max_horizon={self.max_horizon}; "
                "three nested windows must fit (3 * (min_window - 1) <= max_horizon)"
            )
        return self


Range = tuple[float, float]
Vec3 = tuple[float, float, float]


def _ordered(name: str, pair: tuple, strict: bool = True) -> None:
    lo, hi = pair
    if (strict and not lo < hi) or (not strict and not lo <= hi):
        raise ValueError(f"{name}: must have lo {'<' if strict else '<='} hi, got [{lo}, {hi}]")


class ScenesParams(ParamsSection):
    """Randomized warehouses and their six NL tasks (stage ``scenes``)."""

    n_envs: int = Field(ge=1, le=1000)
    workspace: Vec3  # room size W x D x H (m); the workspace is [0, W] x [0, D] x [0, H]
    n_shelves: tuple[int, int]  # inclusive range of assets of each kind per warehouse
    n_crates: tuple[int, int]
    n_pallets: tuple[int, int]
    n_tables: tuple[int, int]
    n_targets: tuple[int, int]  # targets per warehouse, the start pad included
    start_half: Vec3  # half-widths of the start region S (m)
    target_half: Vec3  # half-widths of a target box, sized for a Mavic 2 Pro (m)
    clearance: float = Field(gt=0)  # S and targets keep this from obstacles and walls (>= crate.margin)
    grid_step: float = Field(gt=0)  # resolution of the solvability check (m)
    max_resamples: int = Field(ge=1)  # unsolvable draws are redrawn at most this often
    min_gap: float = Field(ge=0)  # aisle between obstacles, and from the walls (m)
    min_target_separation: float = Field(ge=0)  # between target centres (m)

    @model_validator(mode="after")
    def _consistent(self) -> ScenesParams:
        for name in ("n_shelves", "n_crates", "n_pallets", "n_tables", "n_targets"):
            _ordered(name, getattr(self, name), strict=False)
            if getattr(self, name)[0] < 0:
                raise ValueError(f"{name}: counts must be >= 0")
        if self.n_targets[0] < 4:
            raise ValueError("n_targets: the low end must be >= 4 (the start pad and three for reach_three)")
        if min(self.workspace) <= 0 or min(self.start_half) <= 0 or min(self.target_half) <= 0:
            raise ValueError("workspace: sizes and half-widths must be positive")
        return self


class CrateSolverParams(ParamsSection):
    """Margins of the Bézier QPs' solve (see lvla.crate.qp for why they keep rounding inside the bounds)."""

    box_margin: float = Field(ge=0)  # m: boxes shrunk by this inside the solver
    limit_margin: float = Field(ge=0, lt=0.5)  # v_max and a_max scaled by 1 - this inside the solver


class CrateParams(ParamsSection):
    """CRATE certified demonstrations (stage ``crate``; Appendix CRATE)."""

    margin: float = Field(gt=0)  # m: roadmap clearance from obstacles and walls
    clearance: float = Field(gt=0)  # δ: corridor clearance
    grid_step: float = Field(gt=0)  # roadmap grid spacing (m)
    connect_radius: float = Field(gt=0)  # r_c (m)
    n_routes: int = Field(ge=1)  # n_r
    route_penalty: float = Field(gt=1)  # β
    growth_step: float = Field(gt=0)  # corridor growth per face per round (m)
    max_box_extent: float = Field(gt=0)  # largest corridor box edge (m)
    timings_per_route: int = Field(ge=1)  # distinct T per route (one factorization each)
    draws_per_timing: int = Field(ge=1)  # attractor/start draws sharing a timing
    sigma: float = Field(ge=0)  # σ: attractor spread, in box half-widths
    attractor_weight: float = Field(ge=0)  # λ
    duration_range: Range  # [T_lo, T_hi] (s)
    t_max: float = Field(gt=0)  # T_max (s)
    degree: int = Field(ge=4, le=9)  # d
    v_max: float = Field(gt=0)  # m/s per axis
    a_max: float = Field(gt=0)  # m/s² per axis
    dirichlet_kappa: float | None = Field(gt=0)  # κ of w ~ Dir(κ ℓ̄); null: w_q = ℓ_q
    max_trajectories_per_task: int = Field(ge=1)
    shared_starts: int | None = Field(ge=1)  # ours: fixed starts per instance that its draws share (null: each its own)
    inner_min_width: float = Field(gt=0)  # m: G̃_k scales the half-widths of axes wider than this (paper: 0.2)
    inner_scale: float = Field(gt=0, le=1)  # G̃_k's half-widths there, a fraction of G_k's (paper: 0.5)
    solver: CrateSolverParams

    @model_validator(mode="after")
    def _consistent(self) -> CrateParams:
        _ordered("duration_range", self.duration_range)
        if self.duration_range[0] <= 0 or self.duration_range[1] > self.t_max:
            raise ValueError(f"duration_range: must lie in (0, t_max = {self.t_max}], got {list(self.duration_range)}")
        if not self.margin > self.clearance:
            raise ValueError(f"margin: must exceed clearance (m > δ) so a corridor fits, got {self.margin}")
        if self.connect_radius < self.grid_step:
            raise ValueError(f"connect_radius: must be >= grid_step ({self.grid_step}) or the grid has no edges")
        return self


class SimParams(ParamsSection):
    """The closed-loop simulator (lvla.sim.simulator): tracking, disturbance, heading rule."""

    mode: Literal["kinematic", "dynamic"]  # position updates, or a PD-driven free body
    sigma_w: float = Field(ge=0)  # m: std of the disturbance w_t added per step and axis
    v_max: float = Field(gt=0)  # m/s per axis
    kp: float = Field(gt=0)  # 1/s² (dynamic mode)
    kd: float = Field(ge=0)  # 1/s (dynamic mode)
    thrust_to_weight: float = Field(gt=1)  # thrust limit (dynamic mode)
    physics_dt: float = Field(gt=0, le=0.05)  # s (dynamic mode)
    heading_smoothing: float = Field(gt=0, le=1)  # fraction of the turn towards the travel direction per step
    max_substep: float = Field(gt=0)  # m: collision checks along a kinematic step


class RenderParams(ParamsSection):
    """Egocentric and room-view frames of every demonstration (stage ``render``)."""

    resolution: int = Field(ge=8, le=512)  # square frames (px)
    stride: int = Field(ge=1)  # frames every this many 10 Hz steps of a flight
    hover_stride: int = Field(ge=1)  # and every this many of the hover after it (to monitor.episode_steps)
    shard_size: int = Field(ge=1)  # trajectories per output file (one fan-out task each)


class CuratePretrainParams(ParamsSection):
    """S_pre for the encoder's robust-semantics pre-training."""

    pairs: int = Field(ge=2)  # (trajectory, training formula) pairs, half satisfied, half violated
    validation_fraction: float = Field(ge=0, lt=1)  # held out for validation
    unseen_parameter_pairs: int = Field(ge=0)  # evaluation-only pairs on Unseen Parameter formulas


class CurateEntriesParams(ParamsSection):
    """Evaluation entries per split (paper: 60 / 99 / 56 with 10 initial states)."""

    seen: int = Field(ge=1)
    unseen_parameter: int = Field(ge=1)
    unseen_structure: int = Field(ge=1)
    initial_states: int = Field(ge=1)  # closed-loop rollouts per entry
    max_sat_fraction: float = Field(gt=0, le=1)  # entries whose formula most demos satisfy are trivial


class CurateParams(ParamsSection):
    """Formula-groups, D⁺, P, S_pre and evaluation entries (stage ``curate``; rules in lvla.curate.rules)."""

    start_cells: tuple[int, int, int]  # neighbourhood rule: S cut into this grid of cells
    min_group_size: int = Field(ge=2)  # rollouts per comparable group
    eps_sat: float = Field(ge=0)  # ε⁺ (m): clearly satisfying is ρ >= ε⁺
    eps_viol: float = Field(ge=0)  # ε⁻ (m): clearly violating is ρ <= -ε⁻
    min_satisfying: int = Field(ge=1)
    min_violating: int = Field(ge=1)
    sat_fraction: tuple[float, float]  # satisfied fraction of a kept group
    max_ambiguous_fraction: float = Field(ge=0, le=1)  # of rollouts with -ε⁻ < ρ < ε⁺
    max_formulas_per_group: int = Field(ge=1)
    max_start_distance: float = Field(gt=0)  # G: m between the initial states of a pair
    max_pairs_per_positive: int = Field(ge=1)  # G
    window_stride: int = Field(ge=1)  # action-window starts W_i every this many steps
    window_horizon: int | None = Field(ge=0)  # ours: W_i only at steps <= this (None: the whole flight)
    pretrain: CuratePretrainParams
    entries: CurateEntriesParams

    @model_validator(mode="after")
    def _consistent(self) -> CurateParams:
        _ordered("sat_fraction", self.sat_fraction, strict=False)
        if not 0 <= self.sat_fraction[0] <= self.sat_fraction[1] <= 1:
            raise ValueError(f"sat_fraction: must lie in [0, 1], got {list(self.sat_fraction)}")
        if min(self.start_cells) < 1:
            raise ValueError(f"start_cells: every axis needs >= 1 cell, got {list(self.start_cells)}")
        return self


class EncoderArchitectureParams(ParamsSection):
    """The STL syntax-graph encoder E_STL (lvla.models.stl_encoder): read by pre-training and by every policy."""

    width: int = Field(ge=4)  # GCN width
    layers: int = Field(ge=1)  # GCNConv rounds, child → parent
    out_dim: int = Field(ge=4)  # E_STL(φ) dimension
    time_scale: float = Field(gt=0)  # temporal bounds are divided by this (steps)
    threshold_scale: float = Field(gt=0)  # thresholds are divided by this (m)


class EncoderPretrainParams(ParamsSection):
    """Robust-semantics pre-training of E_STL (stage ``pretrain_encoder`` only)."""

    traj_width: int = Field(ge=4)  # E_traj width (discarded after pre-training)
    head_width: int = Field(ge=4)  # g_ψ width (discarded after pre-training)
    epochs: int = Field(ge=1)
    batch_size: int = Field(ge=1)
    lr: float = Field(gt=0)
    weight_decay: float = Field(ge=0)
    huber_delta: float = Field(gt=0)  # δ of H_δ
    rho_scale: float = Field(gt=0)  # c in tanh(ρ / c) (m)


class EncoderParams(ParamsSection):
    """The STL encoder: its architecture (a dependency of every training stage) and its pre-training."""

    architecture: EncoderArchitectureParams
    pretrain: EncoderPretrainParams


class PolicyParams(ParamsSection):
    """The π0.5-shaped policy (lvla.models.policy); frames come at render.resolution."""

    width: int = Field(ge=8)  # prefix transformer width
    expert_width: int = Field(ge=8)  # action expert width
    layers: int = Field(ge=1)
    heads: int = Field(ge=1)
    head_dim: int = Field(ge=4)
    mlp_ratio: int = Field(ge=1)
    chunk: int = Field(ge=1)  # K actions per query
    actions_per_token: int = Field(ge=1)  # consecutive actions per action-expert token (divides chunk)
    inference_steps: int = Field(ge=1)  # Euler steps
    use_state: bool  # a drone-state token in the prefix
    use_time: bool  # the episode step is part of the state token (progress through the task, the formula's clock)
    # assets: a token per asset of the scene description; referenced: each also marked with the rank at which the
    # instruction names it; none: pixels and words only (lvla.models.scene)
    scene_input: Literal["referenced", "assets", "none"]
    spec_input: Literal["graph", "text", "none"]  # overridden per method by the train stages
    spec_location: Literal["prefix", "action_expert"]
    n_spec: int = Field(ge=1)  # N_spec specification tokens
    max_instruction_tokens: int = Field(ge=4)
    max_formula_tokens: int = Field(ge=8)  # the formula as text (prompt variant)
    lora_prefix_rank: int = Field(ge=0)  # 0 = full fine-tuning (the paper: 16)
    lora_prefix_alpha: float = Field(gt=0)
    lora_expert_rank: int = Field(ge=0)  # (the paper: 32)
    lora_expert_alpha: float = Field(gt=0)


class MethodParams(ParamsSection):
    """One compared method (lvla.train.methods). ``init_artifact`` and ``encoder_artifact`` are the files it
    starts from and ``data_artifact`` the file it trains on, its DVC dependencies through the train foreach; the
    stage checks them against ``init``, ``encoder`` and ``data`` (a method with no such input names the
    demonstrations, which every method reads). So the STL-blind base does not depend on the curate stage."""

    objective: Literal["flow_matching", "smooth", "ipo"]
    data: Literal["demonstrations", "d_plus", "pairs"]
    init: str | None  # the method it starts from (None: from scratch)
    spec_input: Literal["graph", "text", "none"]
    spec_location: Literal["prefix", "action_expert"]
    encoder: Literal["pretrained", "random"]
    steps: int = Field(ge=1)
    smooth_weight: float = Field(ge=0)  # λ_ρ (objective smooth)
    init_artifact: str
    encoder_artifact: str
    data_artifact: str  # what it trains on: D (crate's trajectories), D⁺ (curate's demos) or P (curate's pairs)
    optim: dict[str, float | int | str | None]  # this method's values of train.common or objective keys

    @model_validator(mode="after")
    def _consistent(self) -> MethodParams:
        known = sorted(set(TrainCommonParams.model_fields) | set(OBJECTIVE_SECTIONS[self.objective].model_fields))
        unknown = sorted(set(self.optim) - set(known))
        if unknown:
            raise ValueError(
                f"optim: {unknown} are not keys of train.common or train.objectives.{self.objective}; known: {known}"
            )
        if (self.objective == "ipo") != (self.data == "pairs"):
            raise ValueError("data: the ipo objective trains on pairs, and only it does")
        if self.objective == "smooth" and self.smooth_weight <= 0:
            raise ValueError("smooth_weight: the smooth objective needs a positive λ_ρ")
        if self.init is None and not (self.data == "demonstrations" and self.spec_input == "none"):
            raise ValueError("init: only the STL-blind base (data demonstrations, spec_input none) starts from scratch")
        return self

    @property
    def loads_pretrained_encoder(self) -> bool:
        """Whether the method starts its STL pathway from the pre-trained E_STL (Stage 2 inherits it instead)."""
        uses = self.spec_input == "graph" and self.encoder == "pretrained" and self.init is not None
        return uses and self.objective != "ipo"


class TrainCommonParams(ParamsSection):
    """Optimisation settings shared by every method (stages ``train@<method>``)."""

    batch_size: int = Field(ge=1)
    lr: float = Field(gt=0)
    warmup: int = Field(ge=1)
    weight_decay: float = Field(ge=0)
    grad_clip: float = Field(gt=0)
    save_every: int = Field(ge=1)  # resumable state every this many steps
    log_every: int = Field(ge=1)
    state_noise: float = Field(ge=0)  # m: observed positions displaced by N(0, σ²) in flow matching (recoveries)
    ema_decay: float = Field(ge=0, lt=1)  # 0: keep the last weights; else their moving average (lvla.train.ema)
    snapshots: int = Field(ge=1)  # evenly spaced copies of the weights, the last the final (the learning curve)
    precision: Literal["fp32", "bf16"]  # bf16: autocast of the forward pass (pays from width 256 on this CPU)
    # ours: how a method starting from the STL-blind base initialises the fresh projection W_p of Z_φ (random:
    # PyTorch's default; zero: Z_φ enters as one constant token, the same at every training seed)
    spec_projection_init: Literal["random", "zero"]


class FlowMatchingParams(ParamsSection):
    """Conditional flow matching (stages whose method has ``objective: flow_matching``)."""

    # ours: flow draws (ε, t) per sampled context, the prefix encoded once for all of them (openpi draws one);
    # the expert is 15 % of a step, so more draws per context buy a lower-variance gradient cheaply
    noise_draws: int = Field(ge=1)
    # ours, off at 0: at τ = 0 each D⁺ chunk also labels this many nearest other starts of its comparable group, so
    # one observation carries different chunks under different φ (issue 32); D⁺ methods only (not the base's D)
    shared_starts: int = Field(ge=0)
    # ours: each shared-start sample enters the draw this many times (1: as often as a D⁺ sample); on its own, at
    # 400 steps, a shared start is drawn about once per (group, φ), too rarely to learn what φ decides there
    shared_weight: int = Field(ge=1)
    # ours: with shared_starts, also label the later window starts where the two rollouts are within this many
    # metres (None: the start only); routes part after the first chunk, so the choice is made there too
    shared_gap: float | None = Field(gt=0)
    # ours: with shared_starts, a shared label merges onto its own rollout's path over this many actions (None: it
    # keeps the start's offset all along, so the flight it teaches runs beside the demonstrated one, where later
    # contexts were never seen); eval.actions_per_query actions is one query
    shared_merge: int | None = Field(ge=1)
    # ours, off at 0: the share of rows trained with φ left out, so the policy also learns the STL-blind velocity
    # v_∅ that classifier-free guidance (eval.guidance) sets v_φ against; STL-conditioned policies only
    spec_dropout: float = Field(ge=0, lt=1)
    swap_weight: float = Field(ge=0)  # ours: λ_swap of the formula-swap margin in flow matching (0: the paper)
    swap_margin: float = Field(ge=0)  # ours: its margin m in flow-matching loss units


class SmoothParams(ParamsSection):
    """The smooth robust semantics objective L_FM + λ_ρ(−ρ̃); λ_ρ is per method (``smooth_weight``)."""

    beta: float = Field(gt=0)  # inverse temperature of ρ̃


class IpoParams(ParamsSection):
    """Trajectory-level IPO with the preferred-rollout anchor (Stage 2)."""

    beta: float = Field(gt=0)  # β
    margin: float = Field(ge=0)  # c
    delta: float = Field(gt=0)  # δ' of the Huber loss
    anchor_weight: float = Field(ge=0)  # λ
    windows: int = Field(ge=1)  # |W_i|
    window_gap: float | None = Field(gt=0)  # m: W_i only where the two rollouts are this close (None: any step)
    window_horizon: int | None = Field(ge=0)  # ours: W_i only at steps <= this, where φ decides (None: any step)
    reversed_windows: int = Field(ge=0)  # ours: windows per pair judged in o⁻, where only φ prefers a⁺ (0: the paper)
    reversed_gap: float | None = Field(
        gt=0
    )  # ours: m: reversed windows only where the rollouts are this close (None: window_gap)
    flight_weight: float = Field(ge=0)  # ours: flow matching on p⁺'s whole flight beside IPO (0: the paper)
    formula_weight: float = Field(ge=0)  # ours: IPO of a⁺ under φ over a⁺ under a formula p⁺ violates (0: the paper)
    pairs_per_step: int = Field(ge=1)
    validation_pairs: float = Field(ge=0, lt=1)  # fraction of P held out for the Δ > 0 check


OBJECTIVE_SECTIONS: dict[str, type[ParamsSection]] = {
    "flow_matching": FlowMatchingParams,
    "smooth": SmoothParams,
    "ipo": IpoParams,
}


class ObjectivesParams(ParamsSection):
    """Per-objective settings: a ``train@<method>`` stage depends on its own objective's section only."""

    flow_matching: FlowMatchingParams
    smooth: SmoothParams
    ipo: IpoParams


class TrainParams(ParamsSection):
    """Post-training (stages ``train@<method>``): shared optimisation, per-objective settings, the methods."""

    common: TrainCommonParams
    objectives: ObjectivesParams
    methods: dict[str, MethodParams]

    @model_validator(mode="after")
    def _graph(self) -> TrainParams:
        for name, m in self.methods.items():
            if m.init is not None and m.init not in self.methods:
                raise ValueError(f"methods.{name}.init: unknown method {m.init!r}; known: {sorted(self.methods)}")
            seen, at = {name}, m.init
            while at is not None:
                if at in seen:
                    raise ValueError(f"methods.{name}.init: the init chain loops through {at!r}")
                seen.add(at)
                at = self.methods[at].init if at in self.methods else None
            if m.objective == "ipo" and m.init in self.methods:
                parent = self.methods[m.init]
                if (parent.spec_input, parent.spec_location) != (m.spec_input, m.spec_location):
                    raise ValueError(f"methods.{name}.spec_input: Stage 2 must keep the spec pathway of {m.init!r}")
            section = getattr(self.objectives, m.objective)
            for shared in (self.common, section):  # the merge itself is lvla.train.settings; here only the values
                own = {k: v for k, v in m.optim.items() if k in type(shared).model_fields}
                try:  # strict: training receives the value as written, so "8" or 4.0 for an int must fail here
                    type(shared).model_validate(shared.model_dump() | own, strict=True)
                except ValidationError as err:
                    first = err.errors()[0]
                    key = ".".join(map(str, first["loc"]))
                    raise ValueError(f"methods.{name}.optim.{key}: {first['msg']} (got {first['input']!r})") from None
            _check_swap_terms(name, m, section.model_dump() | dict(m.optim))
        return self


def _check_swap_terms(name: str, m: MethodParams, settings: dict[str, Any]) -> None:
    """The formula-swap terms (ours) score one observation under φ and under φ̃: they need φ in the policy, and the
    flow-matching margin also D⁺'s formulas and a single flow draw per context (it scores one draw on each side)."""
    key = next((k for k in ("swap_weight", "formula_weight") if settings.get(k)), None)
    if key is None:
        return
    if key == "swap_weight" and m.data != "d_plus":
        raise ValueError(
            f"methods.{name}: swap_weight needs D⁺ (data: d_plus), whose rows carry φ, got {m.data}; "
            "set it in the D⁺ methods' optim rather than in train.objectives.flow_matching"
        )
    if m.spec_input == "none":
        raise ValueError(f"methods.{name}: {key} needs an STL-conditioned policy (spec_input graph or text), got none")
    if key == "swap_weight" and settings["noise_draws"] != 1:
        raise ValueError(
            f"methods.{name}: swap_weight scores one flow draw per context; set noise_draws to 1 "
            f"(train.objectives.flow_matching or this method's optim), got {settings['noise_draws']}"
        )


class MonitorParams(ParamsSection):
    """Offline robust semantics ρ(s, φ) (stage ``monitor``)."""

    backend: Literal["vectorized", "rtamt"]
    episode_steps: int = Field(ge=2)  # samples per evaluated trajectory; shorter ones hold their last state
    rtamt_check_pairs: int = Field(ge=0)  # random (trajectory, formula) pairs re-evaluated by rtamt


class EvalParams(ParamsSection):
    """Closed-loop evaluation (stages ``eval@<method>``); an episode has ``monitor.episode_steps`` samples."""

    actions_per_query: int = Field(ge=1)  # actions of each chunk executed before the next query (<= policy.chunk)
    # ours: ε ~ N(0, noise_scale² I) at inference (1: the paper's N(0, I)); a narrower draw keeps the chunks nearer
    # the flow's centre, where the near misses of the target boxes come from its tails
    noise_scale: float = Field(ge=0)
    # ours: classifier-free guidance v_∅ + w (v_φ − v_∅) on φ at inference, v_∅ the velocity with φ left out
    # (1: none, the paper); an STL-blind policy ignores it
    guidance: float = Field(ge=0)
    bootstrap_resamples: int = Field(ge=100)  # percentile bootstrap of every rate
    confidence: float = Field(gt=0, lt=1)  # level of the bootstrap intervals


class ReportParams(ParamsSection):
    """The paper's tables and figures, ours beside theirs (stage ``report``)."""

    comparisons: tuple[tuple[str, str], ...]  # (a, b): paired differences a − b on the same rollouts
    example_methods: tuple[str, str]  # the two methods whose rollouts are drawn over the scene
    rollout_examples: int = Field(ge=1, le=12)  # entries drawn, those where the second gains most first
    selection_entries: int = Field(ge=0)  # the first this many Seen entries chose every swept setting; the
    # comparisons are also given on the Seen entries after them alone, which chose nothing


class Params(ParamsSection):
    """The whole of params.yaml."""

    seed: int = Field(ge=0, lt=2**32)  # global seed; every stage derives its own from it
    rate_hz: float = Field(gt=0)  # control and sample rate: STL bounds and trajectories are in its steps
    orchestration: OrchestrationParams
    tracking: TrackingParams
    stl: StlParams
    formulas: FormulasParams
    scenes: ScenesParams
    crate: CrateParams
    sim: SimParams
    render: RenderParams
    monitor: MonitorParams
    curate: CurateParams
    encoder: EncoderParams
    policy: PolicyParams
    train: TrainParams
    eval: EvalParams
    report: ReportParams

    @model_validator(mode="after")
    def _episodes_cover_formulas_and_flights(self) -> Params:
        longest = int(round(self.crate.t_max * self.rate_hz)) + 1
        if self.monitor.episode_steps < max(self.formulas.max_horizon + 1, longest):
            raise ValueError(
                f"monitor.episode_steps: {self.monitor.episode_steps} is too short; it must cover the longest formula "
                f"(formulas.max_horizon + 1 = {self.formulas.max_horizon + 1}) and the longest flight "
                f"(crate.t_max * rate_hz + 1 = {longest})"
            )
        for axis, name in enumerate("xyz"):
            lo, hi = self.formulas.thresholds.get(name, (0.0, 0.0))
            if name in self.stl.signals and not 0.0 <= lo < hi <= self.scenes.workspace[axis]:
                raise ValueError(
                    f"formulas.thresholds.{name}: [{lo}, {hi}] must lie inside the room, "
                    f"[0, {self.scenes.workspace[axis]}] (scenes.workspace)"
                )
        if self.render.resolution % 16:
            raise ValueError(
                f"render.resolution: {self.render.resolution} must be a multiple of 16 (the policy's 16 px patches)"
            )
        if self.curate.window_stride % self.render.stride:
            raise ValueError(
                f"curate.window_stride: {self.curate.window_stride} must be a multiple of render.stride "
                f"({self.render.stride}) so every window start has rendered frames"
            )
        if self.policy.chunk % self.policy.actions_per_token:
            raise ValueError(
                f"policy.actions_per_token: {self.policy.actions_per_token} must divide policy.chunk "
                f"({self.policy.chunk}): each expert token carries that many whole actions"
            )
        if self.eval.actions_per_query > self.policy.chunk:
            raise ValueError(
                f"eval.actions_per_query: {self.eval.actions_per_query} exceeds the policy's chunk of "
                f"{self.policy.chunk} actions (policy.chunk)"
            )
        if self.scenes.clearance < self.crate.margin:
            raise ValueError(
                f"scenes.clearance: {self.scenes.clearance} must be >= crate.margin ({self.crate.margin}) so the start "
                "and every target connect to the roadmap"
            )
        return self

    @model_validator(mode="after")
    def _report_names_known_methods(self) -> Params:
        named = [m for pair in self.report.comparisons for m in pair] + list(self.report.example_methods)
        unknown = sorted(set(named) - set(self.train.methods))
        if unknown:
            raise ValueError(f"report: methods {unknown} are not in train.methods ({sorted(self.train.methods)})")
        return self

    @model_validator(mode="after")
    def _thresholds_cover_vocabulary(self) -> Params:
        given, vocab = set(self.formulas.thresholds), set(self.stl.signals)
        if given != vocab:
            raise ValueError(
                "formulas.thresholds: must give a range for exactly the signals of stl.signals "
                f"{list(self.stl.signals)}; missing {sorted(vocab - given)}, "
                f"not in the vocabulary {sorted(given - vocab)}"
            )
        return self


def validate(data: Any, source: str = "params") -> Params:
    """Validate a parsed params mapping, raising one :class:`ParamsError` naming every bad key."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParamsError(f"{source}: expected a mapping of sections at the top level, got {type(data).__name__}")
    try:
        return Params.model_validate(data)
    except ValidationError as err:
        lines = [_describe(e, data) for e in err.errors()]
        raise ParamsError(f"{source}: {len(lines)} invalid value(s)\n" + "\n".join(lines)) from None


def _describe(error: dict[str, Any], data: dict[str, Any]) -> str:
    loc = [str(p) for p in error["loc"]]
    key = ".".join(loc) or "<top level>"
    if error["type"] == "extra_forbidden":
        allowed = _allowed_keys(error["loc"][:-1])
        hint = difflib.get_close_matches(loc[-1], allowed, n=1)
        suggestion = f" (did you mean {'.'.join([*loc[:-1], hint[0]])!r}?)" if hint else ""
        return f"  {key}: unknown key{suggestion}; allowed here: {', '.join(sorted(allowed))}"
    msg = error["msg"].removeprefix("Value error, ")
    if error["type"] == "value_error" and (m := _RELATIVE_KEY.match(msg)):
        # Validators start their message with the key they judge, relative to their section.
        return f"  {'.'.join([*loc, m.group(1)])}: {msg[m.end() :]}"
    got = f" (got {error['input']!r})" if error["type"] != "missing" and not isinstance(error["input"], dict) else ""
    return f"  {key}: {msg}{got}"


def _allowed_keys(loc: tuple[Any, ...]) -> list[str]:
    """Field names of the section at ``loc`` (a pydantic error location)."""
    model: type[BaseModel] = Params
    for part in loc:
        annotation = model.model_fields[str(part)].annotation
        if not (isinstance(annotation, type) and issubclass(annotation, BaseModel)):
            return []
        model = annotation
    return list(model.model_fields)


class _Loader(yaml.SafeLoader):
    """The safe loader, reading ``3e-05`` as a float as YAML 1.2 does: PyYAML (YAML 1.1) wants a dot and reads it
    as text, while DVC (a YAML 1.2 reader) and ``dvc exp run -S …=3e-5``, which writes it so, take it as a number."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"), list("-+0123456789")
)


def read_yaml(path: Path) -> Any:
    """Read a YAML file with the safe loader, with a clear error for a missing or malformed file."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ParamsError(f"{path}: no such params file") from None
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)
    except yaml.YAMLError as err:
        raise ParamsError(f"{path}: not valid YAML: {err}") from None


def merge(base: dict[str, Any], overlay: dict[str, Any]) -> dict[str, Any]:
    """Deep-merge ``overlay`` onto ``base``: mappings merge key by key, anything else replaces."""
    out = dict(base)
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def load(path: Path | str = "params.yaml", overlay: Path | str | None = None) -> Params:
    """Load and validate params.yaml, optionally with a profile overlay merged on top."""
    path = Path(path)
    data = read_yaml(path) or {}
    source = str(path)
    if overlay is not None:
        extra = read_yaml(Path(overlay)) or {}
        if not isinstance(extra, dict) or not isinstance(data, dict):
            raise ParamsError(f"{overlay}: a profile must be a mapping of sections")
        data, source = merge(data, extra), f"{path} + {overlay}"
    return validate(data, source)


def dump(params: Params) -> str:
    """The params as YAML text, every value explicit (what `lvla params apply` writes)."""
    return yaml.safe_dump(params.model_dump(mode="json"), sort_keys=False)
