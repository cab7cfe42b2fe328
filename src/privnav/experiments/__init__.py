"""Experiments: a config of runs (local or Ray Tune), their reports, and the demo."""
