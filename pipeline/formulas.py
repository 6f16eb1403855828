"""Stage `formulas`: the candidate formula bank Φ and the evaluation formula sets."""

from __future__ import annotations

from types import SimpleNamespace

from _common import run_stage

from lvla import config
from lvla.artifacts import write_parquet
from lvla.errors import ParamsError
from lvla.stl.bank import BankConfig, BankError, build_bank
from lvla.stl.tables import BANK_SCHEMA, split_counts, structures_of
from lvla.tracking import Tracker


def formulas(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    try:
        bank = build_bank(BankConfig.from_params(params.formulas, params.stl.signals), params.seed)
    except BankError as err:
        raise ParamsError(
            f"{err}. Params: formulas.thresholds, formulas.threshold_decimals, formulas.max_horizon, "
            "formulas.per_structure"
        ) from None
    write_parquet(bank, io.bank, BANK_SCHEMA)
    per_split = split_counts(bank)
    held_out = structures_of(bank, "unseen_structure").tolist()
    tracker.log_metrics({f"formulas_{k}": v for k, v in per_split.items()} | {"mean_horizon": bank.horizon.mean()})
    tracker.set_tags({"held_out_structures": ",".join(map(str, held_out))})
    tracker.log_artifact(io.bank)
    splits = ", ".join(f"{k} {v}" for k, v in per_split.items())
    return f"{len(bank)} formulas ({splits}) over {bank.structure_id.nunique()} structures, held out {held_out}"


if __name__ == "__main__":
    run_stage("formulas", formulas, paths=("bank",))
