"""``uvmms run``'s options for runs with the wall clock and other processes in the loop:
``--realtime [FACTOR]`` (``orchestrator.pacing.Pacer``) and ``--external UNIT=ENDPOINT``
(``uvmms_bridge``: that unit served by a client process over ZeroMQ). The CLI calls this
module in a few lines; everything these options need is here."""
from __future__ import annotations

from dataclasses import dataclass, field

MODES = ("lock-step", "free-running")


def add_arguments(parser) -> None:
    parser.add_argument("--realtime", nargs="?", const="1", default=None, metavar="FACTOR",
                        help="pace the run against the wall clock, FACTOR times real time (default 1); "
                             "lateness per step and overruns go to metadata.json and summary.txt")
    parser.add_argument("--external", action="append", metavar="UNIT=ENDPOINT",
                        help="serve a controller unit from another process over ZeroMQ, e.g. "
                             "arm1_controller=tcp://127.0.0.1:5555 (repeatable; docs/external-control.md)")
    parser.add_argument("--external-mode", choices=MODES, default="lock-step",
                        help="lock-step: wait for every reply (default); free-running: use the newest reply")
    parser.add_argument("--external-timeout", default="10", metavar="S",
                        help="wall-clock s to wait for a reply (free-running: between replies; default 10)")
    parser.add_argument("--external-connect-timeout", default="30", metavar="S",
                        help="wall-clock s for a client to connect and answer (default 30)")


@dataclass
class Live:
    factor: float | None = None
    specs: dict = field(default_factory=dict)  # unit -> uvmms_bridge.unit.ExternalSpec
    pacer: object = None
    factories: dict = field(default_factory=dict)

    @property
    def active(self) -> bool:
        return self.factor is not None or bool(self.specs)

    @classmethod
    def from_args(cls, a) -> "Live":
        """The options of ``a`` (argparse); ValueError with one line naming the argument."""
        from orchestrator.pacing import parse_factor

        live = cls()
        if getattr(a, "realtime", None) is not None:
            live.factor = parse_factor(a.realtime)
        items = getattr(a, "external", None) or []
        if items:
            from uvmms_bridge.unit import ExternalSpec

            timeouts = {}
            for opt in ("external_timeout", "external_connect_timeout"):
                text = getattr(a, opt)
                try:
                    timeouts[opt] = float(text)
                except ValueError:
                    timeouts[opt] = float("nan")
                if not timeouts[opt] > 0 or timeouts[opt] == float("inf"):
                    raise ValueError(f"--{opt.replace('_', '-')} {text!r}: expected a positive number of seconds")
            for it in items:
                name, sep, endpoint = it.partition("=")
                if not sep or not name or not endpoint:
                    raise ValueError(f"--external {it!r}: expected UNIT=ENDPOINT, e.g. "
                                     "arm1_controller=tcp://127.0.0.1:5555")
                if name in live.specs:
                    raise ValueError(f"--external {it!r}: unit {name!r} given twice")
                spec = ExternalSpec(endpoint, a.external_mode, timeouts["external_timeout"],
                                    timeouts["external_connect_timeout"])
                bad = spec.problems()
                if bad:
                    raise ValueError(f"--external {it!r}: " + "; ".join(bad))
                live.specs[name] = spec
        return live

    def prepare(self, system) -> None:
        """The external units in place and bound (uvmms_bridge.unit.BridgeError otherwise)."""
        if self.specs:
            from uvmms_bridge.wiring import externalize

            self.factories = externalize(system, self.specs)

    def observers(self) -> list:
        if self.factor is None:
            return []
        from orchestrator.pacing import Pacer

        self.pacer = Pacer(self.factor)
        return [self.pacer]

    def record(self, meta: dict) -> None:
        """meta["realtime"], meta["external"] (after the run, also a failed one)."""
        if self.pacer is not None:
            meta["realtime"] = self.pacer.summary()
        if self.factories:
            meta["external"] = {n: f.unit.report() for n, f in self.factories.items() if f.unit is not None}

    def warnings(self) -> list[str]:
        w = self.pacer.warning() if self.pacer is not None else None
        return [w] if w else []

    def lines(self) -> list[str]:
        """What the summary and the terminal say of the pacing and the external units."""
        out = self.pacer.lines()[:1] if self.pacer is not None else []
        for n, f in self.factories.items():
            r = f.unit.report() if f.unit is not None else None
            if r is None:
                continue
            key = "round_trip" if r["mode"] == "lock-step" else "staleness"
            stat = (f", {key.replace('_', ' ')} p50 {r[key + '_p50_s'] * 1e3:.3f} ms, p99 {r[key + '_p99_s'] * 1e3:.3f} "
                    f"ms, max {r[key + '_max_s'] * 1e3:.3f} ms") if f"{key}_p50_s" in r else ""
            out.append(f"external controller {n} ({r['mode']}, {r['endpoint']}): {r['requests']} requests{stat}")
        return out

    def summary_extra(self) -> dict:
        """The summary's entries: "real time" (the pacing line), "external controllers"
        (each external unit's line, joined)."""
        lines = self.lines()
        out = {}
        if self.pacer is not None:
            out["real time"] = lines.pop(0).removeprefix("real time ")
        if lines:
            out["external controllers"] = "; ".join(ln.removeprefix("external controller ") for ln in lines)
        return out

    def close(self) -> None:
        for f in self.factories.values():
            f.close()
