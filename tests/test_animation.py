"""uvmms animate: the frames' geometry is the physics package's forward kinematics of the
recorded signals; the GIF and the HTML page are written; the page is self-contained and
works in a real (headless) browser."""
import json
import os
import re

import numpy as np
import pytest

from conftest import ROOT

import uvmms_physics as up
from orchestrator.recording import read_csv
from uvmms.animation import animate, read_run, run_frames
from uvmms.animation.geometry import vehicle_outline
from uvmms.cli import main
from uvmms_physics import spatial


@pytest.fixture(scope="module")
def spiral_run(tmp_path_factory):
    """Scenario 6.6 (the spiral, arm 1 in task space) over 1 s, monolithic: 101 rows."""
    out = tmp_path_factory.mktemp("anim_runs")
    assert main(["run", str(ROOT / "scenarios" / "paper_6_6.yaml"), "--approach", "coarse", "--stop", "1",
                 "--out", str(out), "--no-plots", "--quiet"]) == 0
    (folder,) = out.iterdir()
    return folder


@pytest.fixture(scope="module")
def animated(spiral_run, tmp_path_factory):
    out = tmp_path_factory.mktemp("anim_out")
    assert main(["animate", str(spiral_run), "--out", str(out), "--gif", "--html", "--frame", "0.5",
                 "--frames", "10"]) == 0
    return out


def test_frames_equal_forward_kinematics(spiral_run, paper_model):
    """At 10 sampled rows every drawn point (attachment points, link frame origins, end
    effectors, hull corners, thrusters, the end effector at the joint references) equals
    uvmms_physics.forward_kinematics of the recorded row, evaluated here with the recorded
    twist and joint rates as well (positions must not depend on them), to 1e-12 m.
    Measured: 0 (the same arithmetic on the same numbers)."""
    run = read_run(spiral_run)
    fr = run_frames(run)
    cols, units, data = read_csv(spiral_run / "signals.csv")
    assert len(fr) == len(data) == 101
    m = paper_model
    col = lambda name: data[:, cols.index(name)]  # noqa: E731
    d = up.create_data(m)
    out = vehicle_outline(m)
    rows = np.random.default_rng(15).choice(len(data), 10, replace=False)
    for i in rows:
        p = np.array([col(f"vehicle.p_{j}")[i] for j in (1, 2, 3)])
        Q = spatial.quat_from_rpy(*(col(f"vehicle.{a}")[i] for a in ("roll", "pitch", "yaw")))
        nu = np.array([col(f"vehicle.nu_{j}")[i] for j in range(1, 7)])
        names = [(a.name, j) for a in m.spec.arms for j in range(1, len(a.joints) + 1)]
        q = np.array([col(f"{a}.q_{j}")[i] for a, j in names])
        qd = np.array([col(f"{a}.qd_{j}")[i] for a, j in names])
        q_d = np.array([col(f"references.{a}_q_d_{j}")[i] for a, j in names])
        kin = up.forward_kinematics(m, d, p, Q, nu, q, qd)
        assert fr.t[i] == data[i, 0]
        for k in range(m.n_arms):
            lo, hi = int(m.arm_lo[k]), int(m.arm_hi[k])
            np.testing.assert_allclose(fr.arms[k][i, 1:-1], kin.p[lo:hi], rtol=0, atol=1e-12)
            np.testing.assert_allclose(fr.arms[k][i, -1], kin.p_ee[k], rtol=0, atol=1e-12)
            np.testing.assert_allclose(fr.arms[k][i, 0], kin.p[0] + kin.R[0] @ m.oTA[k, :3, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(fr.p_ee[i], kin.p_ee, rtol=0, atol=1e-12)
        np.testing.assert_allclose(fr.box[i], kin.p[0] + out.box @ kin.R[0].T, rtol=0, atol=1e-12)
        np.testing.assert_allclose(fr.thrusters[i], kin.p[0] + out.thrusters @ kin.R[0].T, rtol=0, atol=1e-12)
        kin_d = up.forward_kinematics(m, d, p, Q, nu, q_d, qd)
        np.testing.assert_allclose(fr.p_ee_ref[i], kin_d.p_ee, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(fr.p_ref[i], [col(f"references.eta_d_{a}")[i] for a in "xyz"])
    # and the run's own record of the end effectors (from its full state, quaternion not
    # rebuilt from roll/pitch/yaw): equal to round-off. Measured 2.8e-16 m; bound 1e-12 m.
    rec = np.stack([np.stack([col(f"{a}.p_ee_{j}") for j in (1, 2, 3)], 1) for a in m.arm_names], 1)
    np.testing.assert_allclose(fr.p_ee, rec, rtol=0, atol=1e-12)


def test_outline_thrusters_reproduce_the_thruster_matrix(paper_model):
    """Each drawn thruster point r and direction d give back T's column: [d; r x d] (eq. 38),
    to 1e-12 (measured 2.8e-17)."""
    o = vehicle_outline(paper_model)
    T = paper_model.thruster_matrix
    np.testing.assert_allclose(o.directions.T, T[:3] / np.linalg.norm(T[:3], axis=0), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.cross(o.thrusters, T[:3].T).T, T[3:], rtol=0, atol=1e-12)
    inside = (o.box.min(0) <= o.thrusters).all() and (o.thrusters <= o.box.max(0)).all()
    assert inside and (o.box.min(0) <= paper_model.oTA[:, :3, 3]).all()


def test_animate_writes_gif_html_and_png(animated):
    from PIL import Image

    files = sorted(p.name for p in animated.iterdir())
    assert files == ["animation.gif", "animation.html", "animation_0.5s.png"]
    with Image.open(animated / "animation.gif") as gif:
        assert gif.n_frames == 10  # --frames 10 of the 101 rows
        gif.seek(0)
        first = np.asarray(gif.convert("RGB")).copy()
        gif.seek(gif.n_frames - 1)
        last = np.asarray(gif.convert("RGB"))
    assert (first != last).any(axis=2).mean() > 0.001  # the system moved (measured: 6.7 % of the pixels differ)


def test_mp4_when_ffmpeg_is_there(spiral_run, tmp_path):
    import shutil
    import subprocess

    from uvmms.animation.video import ffmpeg_available

    if not ffmpeg_available():
        pytest.skip("ffmpeg is not installed: uvmms animate writes a GIF instead (tested above)")
    assert main(["animate", str(spiral_run), "--out", str(tmp_path), "--mp4", "--frames", "5"]) == 0
    mp4 = tmp_path / "animation.mp4"
    assert mp4.read_bytes()[4:8] == b"ftyp"  # an ISO media file
    if shutil.which("ffprobe"):
        info = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                               "stream=nb_read_frames", "-of", "csv=p=0", str(mp4)], capture_output=True, text=True)
        assert info.stdout.strip() == "5"


# a scheme (http:, https:, ftp:, ws:, file: ...), a protocol-relative //host, or HTML/CSS
# that fetches (src=, href=, <link, @import, url(, fetch/XMLHttpRequest/import())
EXTERNAL = re.compile(r"[a-z][a-z0-9+.-]*://|//[a-z0-9-]+\.[a-z0-9.-]+|\bsrc\s*=|\bhref\s*=|<link|@import"
                      r"|url\(|\bfetch\(|XMLHttpRequest|\bimport\(", re.IGNORECASE)


def test_html_page_is_self_contained(animated):
    text = (animated / "animation.html").read_text()
    assert EXTERNAL.findall(text) == []
    assert 20_000 < len(text) < 1_000_000  # data of 101 frames inline (measured 160 kB)
    assert EXTERNAL.findall("<script src='https://cdn.example.org/x.js'></script>")  # the pattern bites


def test_html_page_holds_the_frames(spiral_run, animated):
    """The page's points are the frames' (east-north-up), rounded to html.DECIMALS = 6
    decimals: within 5e-7 m."""
    from uvmms.animation.video import enu

    text = (animated / "animation.html").read_text()
    page = json.loads(re.search(r"const D = (\{.*?\});\n", text, re.S).group(1))
    fr = run_frames(read_run(spiral_run))
    assert page["t"] == fr.t.tolist()
    for k, arm in enumerate(page["arms"]):
        np.testing.assert_allclose(np.reshape(arm["pts"], fr.arms[k].shape), enu(fr.arms[k]), rtol=0, atol=5e-7)
    np.testing.assert_allclose(np.reshape(page["box"], fr.box.shape), enu(fr.box), rtol=0, atol=5e-7)
    np.testing.assert_allclose(np.reshape(page["vp"], fr.vehicle_p.shape), enu(fr.vehicle_p), rtol=0, atol=5e-7)


def test_bad_run_folder_gets_one_line(tmp_path, spiral_run, capsys):
    assert main(["animate", str(tmp_path / "nowhere")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "nowhere: not a run folder" in err
    bad = tmp_path / "run"
    bad.mkdir()
    (bad / "metadata.json").write_text((spiral_run / "metadata.json").read_text())
    lines = (spiral_run / "signals.csv").read_text().splitlines()
    keep = [j for j, c in enumerate(lines[0].split(",")) if c != "arm2.q_3"]
    (bad / "signals.csv").write_text("\n".join(",".join(r.split(",")[j] for j in keep) for r in lines[:5]) + "\n")
    assert main(["animate", str(bad), "--html"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "signals.csv: no column 'arm2.q_3'" in err


def test_html_page_in_headless_chromium(animated):
    """Load the page in headless Chromium (DevTools protocol over a pipe), drag the time
    slider with the mouse and press Play: the frame, the drawn arm points and the canvas
    pixels change, the console shows no error, warning or exception, and the page asked
    for nothing but itself."""
    from cdp_pipe import ChromiumPipe, find_browser

    exe = find_browser()
    if exe is None:
        if os.environ.get("CI") == "true":
            pytest.fail("CI=true but no chromium on PATH: .ci/run installs Debian's chromium")
        pytest.skip("chromium is not installed (apt-get install chromium); CI installs it")
    url = (animated / "animation.html").resolve().as_uri()
    with ChromiumPipe(exe) as b:
        for domain in ("Page", "Runtime", "Log", "Network"):
            b.page(f"{domain}.enable")
        b.page("Emulation.setDeviceMetricsOverride", width=1024, height=900, deviceScaleFactor=1, mobile=False)
        b.navigate(url, ready="typeof uvmmsViewer !== 'undefined'")
        assert b.evaluate("window.uvmmsViewer.frames") == 101
        state = "JSON.stringify([uvmmsViewer.frame, uvmmsViewer.drawn.arms, document.getElementById('label').textContent])"
        pixels = "document.getElementById('view').toDataURL()"
        before, img0 = b.evaluate(state), b.evaluate(pixels)
        rect = b.evaluate("(() => { const r = document.getElementById('time').getBoundingClientRect();"
                          " return [r.left, r.top, r.width, r.height]; })()")
        x0, y = rect[0] + 6, rect[1] + rect[3] / 2  # the thumb, at frame 0
        x1 = rect[0] + 0.7 * rect[2]
        b.page("Input.dispatchMouseEvent", type="mousePressed", x=x0, y=y, button="left", clickCount=1)
        for x in np.linspace(x0, x1, 8)[1:]:
            b.page("Input.dispatchMouseEvent", type="mouseMoved", x=float(x), y=y, button="left", buttons=1)
        b.page("Input.dispatchMouseEvent", type="mouseReleased", x=x1, y=y, button="left", clickCount=1)
        after, img1 = b.evaluate(state), b.evaluate(pixels)
        (f0, arms0, label0), (f1, arms1, label1) = json.loads(before), json.loads(after)
        assert f0 == 0 and 50 < f1 < 90, (f0, f1, rect)  # 70 % along the slider (thumb width aside)
        assert label0 == "t = 0.000 s" and label1 != label0
        moved = max(np.abs(np.subtract(a1, a0)).max() for a0, a1 in zip(arms0, arms1))
        assert moved > 2.0  # px: the arms were drawn elsewhere (measured 97 px)
        assert img1 != img0
        # Play runs the clock on from the slider's frame
        b.evaluate("document.getElementById('play').click()")
        # wait for the clock to move on (up to 10 s: a loaded CI machine may draw few frames)
        b.evaluate(f"new Promise(r => {{ const t0 = Date.now(); (function w() {{"
                   f" if (uvmmsViewer.frame > {f1} || Date.now() - t0 > 10000) r(); else setTimeout(w, 20); }})(); }})")
        assert b.evaluate("uvmmsViewer.frame") > f1
        bad = [e for e in b.events
               if e["method"] == "Runtime.exceptionThrown"
               or e["method"] == "Runtime.consoleAPICalled" and e["params"]["type"] in ("error", "warning", "assert")
               or e["method"] == "Log.entryAdded" and e["params"]["entry"]["level"] in ("error", "warning")]
        assert bad == []
        requests = [e["params"]["request"]["url"] for e in b.events if e["method"] == "Network.requestWillBeSent"]
        assert requests == [url]
        # page.html#t=0.5 opens at that time; the arrow keys step one frame
        b.navigate("about:blank")
        b.events.clear()
        b.navigate(url + "#t=0.5", ready="typeof uvmmsViewer !== 'undefined'")
        assert b.evaluate("uvmmsViewer.frame") == 50
        b.page("Input.dispatchKeyEvent", type="keyDown", key="ArrowRight", code="ArrowRight", windowsVirtualKeyCode=39)
        assert b.evaluate("[uvmmsViewer.frame, document.getElementById('label').textContent]") == [51, "t = 0.510 s"]
        b.evaluate("console.error('probe')")  # the check above would have seen an error
        b.evaluate("new Promise(r => setTimeout(r, 50))")
        assert any(e["method"] == "Runtime.consoleAPICalled" and e["params"]["type"] == "error" for e in b.events)


def test_run_with_animate_writes_it_into_the_run_folder(tmp_path):
    """``uvmms run --animate`` (what ``run-paper`` does for 6.6): the animation sits next to
    signals.csv."""
    assert main(["run", str(ROOT / "scenarios" / "paper_6_6.yaml"), "--approach", "coarse", "--stop", "0.05",
                 "--out", str(tmp_path), "--no-plots", "--quiet", "--animate"]) == 0
    (folder,) = tmp_path.iterdir()
    names = {p.name for p in folder.iterdir()}
    assert {"signals.csv", "animation.html"} <= names and names & {"animation.gif", "animation.mp4"}
    meta = json.loads((folder / "metadata.json").read_text())
    assert set(meta["animation"]) == names - {"signals.csv", "metadata.json", "summary.txt"}


def test_the_vehicle_is_drawn_with_its_geometry():
    """The BlueROV2 file's vehicle.geometry (the 457 x 575 x 254 mm frame) is the drawn box;
    the paper's system has none: its box spans the thrusters and the attachment points."""
    import uvmms_physics as up
    from uvmms.animation.geometry import vehicle_outline
    box = vehicle_outline(up.load_model("systems/bluerov2_heavy.yaml")).box
    assert np.allclose(box.max(0) - box.min(0), [0.457, 0.575, 0.254], rtol=0, atol=1e-15)
    paper = up.load_model("systems/paper_uvmms.yaml")
    pbox = vehicle_outline(paper).box
    assert np.all(pbox.max(0) >= paper.oTA[:, :3, 3].max(0))  # spans the attachment points
