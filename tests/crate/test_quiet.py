"""Native stdout is silenced inside the block only, and nesting restores it."""

from __future__ import annotations

import os

from lvla.crate.quiet import native_stdout_silenced


def test_native_writes_are_dropped_inside_only(capfd):
    os.write(1, b"before\n")
    with native_stdout_silenced():
        os.write(1, b"hidden\n")
        with native_stdout_silenced():
            os.write(1, b"hidden too\n")
        os.write(1, b"still hidden\n")
    os.write(1, b"after\n")
    assert capfd.readouterr().out == "before\nafter\n"
