"""The master algorithm: loads FMUs with fmpy, wires them, steps them, records signals."""
