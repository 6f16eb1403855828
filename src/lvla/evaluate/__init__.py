"""Closed-loop evaluation of a trained policy on the evaluation entries (stage ``eval@<method>``)."""
