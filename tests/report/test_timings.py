"""reports/timings.md: the stage table with the machine that ran it (no timing asserted)."""

from __future__ import annotations

import os

from lvla.report.timings import machine, write_timings


def test_the_table_names_the_machine_and_sums_the_stages(tmp_path):
    rows = [("formulas", 3.0, "2026-12-21 20:05", "abc"), ("train@base", 117.0, "2026-12-21 20:06", "abc")]
    text = write_timings(rows, tmp_path / "timings.md", where="a test CPU").read_text()
    assert "on a test CPU (the machine" in text
    assert "| train@base | 117.0 | 2026-12-21 20:06 | `abc` |" in text
    assert "Total: 120 s (2.0 min) over 2 stages." in text


def test_this_machine_is_described_by_its_cpu_count():
    assert f"{os.cpu_count()} logical CPUs" in machine()
