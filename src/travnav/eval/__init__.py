"""The randomized benchmark (``travnav eval``): a seeded scenario generator, instruction
templates, ground truth from the world, metrics with confidence intervals, and a runner that
fans episodes out on Ray or a local process pool (docs/eval.md)."""
