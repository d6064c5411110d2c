"""The study's results as they come: ``runs.jsonl`` in the output folder, one JSON line per
finished run, appended and flushed to disk as each run ends (a finished run survives a
Ctrl-C, a killed worker or a killed study). A line torn by a crash is ignored on reading."""
from __future__ import annotations

import json
import os
from pathlib import Path

from .output import writing

FILE = "runs.jsonl"
DONE = ("completed", "failed")  # a run's own outcome; "lost" (its worker died, retries spent) is done again


class Store:
    def __init__(self, out: Path):
        self.path = Path(out) / FILE

    def rows(self) -> dict[str, dict]:
        """input_sha256 -> the last row recorded for it."""
        out = {}
        try:
            text = self.path.read_text()
        except FileNotFoundError:
            return out
        for line in text.splitlines():
            try:
                row = json.loads(line)
                out[row["input_sha256"]] = row
            except (ValueError, KeyError, TypeError):
                continue  # a line torn by a crash
        return out

    def append(self, row: dict) -> None:
        line = json.dumps(row, sort_keys=True) + "\n"
        with writing(self.path), open(self.path, "a") as fh:  # one write() of one line: O_APPEND keeps it whole
            fh.write(line)
            fh.flush()
            os.fsync(fh.fileno())
