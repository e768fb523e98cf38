"""Benchmarks: `python -m benchmarks.<name> [--json]`; see benchmarks/README.md."""
