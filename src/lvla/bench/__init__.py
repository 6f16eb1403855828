"""Benchmarks behind `lvla bench <name>`: each prints its numbers and the target it checks."""
