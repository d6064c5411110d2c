"""The master algorithm: loads FMUs with fmpy, wires them, steps them, records signals."""

ALGORITHMS = ("jacobi", "gauss-seidel", "predictor-corrector")  # master.Execution's; the default last
