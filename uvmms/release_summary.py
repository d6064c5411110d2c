"""The vehicle's reaction to a payload's release, from a run's record: what the summary
shows for a scenario with a ``payload``. Self-contained: columns and data of a record
(time first), the release time t2."""
from __future__ import annotations

import numpy as np

POSE = (("vehicle.p_3", "heave z", "m"), ("vehicle.roll", "roll", "rad"), ("vehicle.pitch", "pitch", "rad"))


def release_reaction(columns, data, t2: float, arm: str, window: float = 0.5) -> dict:
    """Pose at t2 (still carried), the largest change of heave, roll and pitch within
    ``window`` s after t2 (and when), and the carrier's reaction wrench on the vehicle at
    its attachment frame just before and just after t2 (``<arm>.w_*``, when recorded)."""
    cols = list(columns)
    data = np.asarray(data, float)
    t = data[:, 0]
    i2 = int(np.searchsorted(t, t2 - 1e-9))
    if i2 >= len(t) - 1:
        return {"t2": float(t2), "recorded": False}
    after = (t > t2 + 1e-9) & (t <= t2 + window + 1e-9)
    out: dict = {"t2": float(t2), "recorded": True, "window": float(window), "pose": {}}
    for col, label, unit in POSE:
        if col not in cols:
            continue
        y = data[:, cols.index(col)]
        d = y[after] - y[i2]
        j = int(np.argmax(np.abs(d)))
        out["pose"][label] = {"at_t2": float(y[i2]), "max_change": float(d[j]), "time": float(t[after][j]),
                              "unit": unit}
    w = [f"{arm}.w_{i}" for i in range(1, 7)]
    if all(c in cols for c in w):
        W = data[:, [cols.index(c) for c in w]]
        out["reaction"] = {"before": W[i2].tolist(), "after": W[i2 + 1].tolist(), "arm": arm}
    return out


def format_release(r: dict) -> list[str]:
    if not r.get("recorded"):
        return [f"  release      at t = {r['t2']:g} s: not in the record"]
    lines = [f"  release      at t = {r['t2']:g} s; vehicle's reaction within {r['window']:g} s:"]
    for label, p in r["pose"].items():
        lines.append(f"    {label:9s} {p['max_change']:+.3e} {p['unit']} "
                     f"(t = {p['time']:.3g} s; {p['at_t2']:+.3e} at t2)")
    if "reaction" in r:
        b, a = r["reaction"]["before"], r["reaction"]["after"]
        lines.append(f"    {r['reaction']['arm']} on the vehicle: force z {b[5]:+.3f} -> {a[5]:+.3f} N, "
                     f"moment |n| {np.linalg.norm(b[:3]):.3f} -> {np.linalg.norm(a[:3]):.3f} N.m")
    return lines


def _switches(carried: np.ndarray, t: np.ndarray, to: float) -> list[float]:
    """Times of the last row before each change of ``carried`` to ``to`` (the switch's time:
    the co-simulation records a pick-up's t1 still free and a release's t2 still carried)."""
    c = carried > 0.5
    return [float(t[i - 1]) for i in range(1, len(c)) if c[i] == bool(to) and c[i - 1] != bool(to)]


def payload_state(columns, data, payload) -> dict:
    """The payload's state from a run's record: carried or released at the end, the pick-up
    and release times seen in ``payload.carried``, the impulse of the pick-up
    (``payload.impulse_*``) and its drift after the release (``payload.p_*``: from the
    release point to the last row). ``recorded`` False when the record has no
    ``payload.carried`` (a user's tool unit without it). Times not stated are None."""
    cols = list(columns)
    data = np.asarray(data, float)
    stated = lambda t: float(t) if np.isfinite(t) else None  # noqa: E731  (None: not stated; JSON has no inf)
    out: dict = {"arm": payload.arm_name, "release_time": stated(payload.release_time),
                 "pickup_time": stated(payload.pickup_time)}
    if "payload.carried" not in cols:
        return {**out, "recorded": False}
    t, c = data[:, 0], data[:, cols.index("payload.carried")]
    out.update(recorded=True, carried_at_end=bool(c[-1] > 0.5), t_end=float(t[-1]),
               picked_up=_switches(c, t, 1), released=_switches(c, t, 0))
    imp = [f"payload.impulse_{i}" for i in range(1, 7)]
    if out["picked_up"] and all(n in cols for n in imp):
        j = int(np.searchsorted(t, out["picked_up"][0] + 1e-9))  # the first carried row
        out["impulse"] = data[j, [cols.index(n) for n in imp]].tolist()
    pos = [f"payload.p_{i}" for i in (1, 2, 3)]
    if out["released"] and all(n in cols for n in pos):
        i2 = int(np.searchsorted(t, out["released"][-1] - 1e-9))
        P = data[:, [cols.index(n) for n in pos]]
        out["drift"] = {"from": P[i2].tolist(), "to": P[-1].tolist(), "displacement": (P[-1] - P[i2]).tolist(),
                        "over_s": float(t[-1] - t[i2])}
    return out


def format_payload(s: dict) -> list[str]:
    if not s.get("recorded"):
        return [f"  payload      at {s['arm']}'s end effector: state not recorded (no payload.carried)"]
    state = "carried" if s["carried_at_end"] else "free"
    lines = [f"  payload      at {s['arm']}'s end effector; at t = {s['t_end']:g} s {state}"]
    for t1 in s["picked_up"]:
        lines.append(f"    picked up  at t = {t1:g} s" + (
            f"; impulse (payload's momentum change): |momentum| {np.linalg.norm(s['impulse'][3:]):.3e} N.s, "
            f"|angular| {np.linalg.norm(s['impulse'][:3]):.3e} N.m.s" if "impulse" in s else ""))
    for t2 in s["released"]:
        lines.append(f"    released   at t = {t2:g} s")
    if "drift" in s:
        d = np.asarray(s["drift"]["displacement"])
        lines.append(f"    drift after the release: {np.linalg.norm(d):.3e} m in {s['drift']['over_s']:g} s "
                     f"(x {d[0]:+.3e}, y {d[1]:+.3e}, z {d[2]:+.3e} m, NED)")
    if not s["picked_up"] and not s["released"]:
        lines.append("    neither picked up nor released in the record")
    return lines


def format_events(events: list[dict]) -> list[str]:
    """One block per event of the run (``info["events"]``, metadata ``events``): time,
    jaw-to-grasp distance and angle, impulse, energy lost, the vehicle's and the joints'
    velocity jumps."""
    lines = []
    for e in events:
        kind, t = e["event"], e["time"]
        if kind == "missed pick-up":
            lines.append(f"  event {kind:14s} at t = {t:g} s: jaw {e['distance']:.4g} m, "
                         f"{np.degrees(e['angle']):.3g} deg from the grasp frame: NOT picked up")
            continue
        line = f"  event {kind:14s} at t = {t:g} s"
        if "distance" in e:
            line += f": jaw {e['distance']:.3g} m, {np.degrees(e['angle']):.3g} deg from the grasp frame"
        lines.append(line)
        J = np.asarray(e.get("impulse", np.zeros(6)), float)
        lines.append(f"    impulse (payload's momentum change) |linear| {np.linalg.norm(J[3:]):.3e} N.s, "
                     f"|angular| {np.linalg.norm(J[:3]):.3e} N.m.s; energy lost {e.get('energy_lost', 0.0):.3e} J"
                     + (f" ({100 * e['energy_lost'] / e['energy_before']:.3g} % of {e['energy_before']:.3e} J)"
                        if e.get("energy_before") else ""))
        if "vehicle_jump" in e:
            v, q = np.asarray(e["vehicle_jump"]), np.asarray(e["joint_jump"])
            lines.append(f"    jumps: vehicle |d omega| {np.linalg.norm(v[:3]):.3e} rad/s, |d v| "
                         f"{np.linalg.norm(v[3:]):.3e} m/s; joints max |d qd| {np.max(np.abs(q)):.3e} "
                         + (f"({e['joints'][int(np.argmax(np.abs(q)))]})" if "joints" in e
                            else f"(joint {int(np.argmax(np.abs(q))) + 1} of {q.size})"))
    return lines


def payload_summary(columns, data, payload, events: list[dict] | None = None) -> tuple[dict, list[str]]:
    """(summary entries, text lines) of a run with a payload: its state, its events
    (``events``: the run's log, when known) and, with a release time inside the record,
    the vehicle's reaction to the release."""
    state = payload_state(columns, data, payload)
    out, lines = {"payload": state}, format_payload(state)
    if events:
        out["events"] = list(events)
        lines += format_events(events)
    t2 = state["released"][-1] if state.get("released") else payload.release_time
    if np.isfinite(t2):
        out["release"] = release_reaction(columns, data, t2, payload.arm_name)
        lines += format_release(out["release"])
    return out, lines
