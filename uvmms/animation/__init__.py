"""A 3-D animation of a recorded run: ``animate`` writes a GIF or MP4 and a self-contained
HTML page from a run folder (``uvmms animate RUN``).

geometry: every frame's points from the signals and the system file (forward kinematics
of the physics package); video: matplotlib GIF/MP4 and PNG frames; html: the offline
interactive page."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .geometry import AnimationError, Frames, frame_rows, read_run, run_frames

__all__ = ["AnimationError", "Frames", "animate", "read_run", "run_frames"]

VIDEO_FRAMES = 120  # frames of a GIF/MP4 (evenly spread over the run)
HTML_FRAMES = 1000  # frames in the HTML page (a 20 s run recorded every 10 ms: every other row)


def animate(run_dir, out=None, *, video: str | None = "auto", html: bool = True, system=None,
            video_frames: int = VIDEO_FRAMES, html_frames: int = HTML_FRAMES, fps: float = 10.0,
            frame_at: float | None = None) -> list[Path]:
    """Write the animation of the run folder ``run_dir`` into ``out`` (default: the run
    folder): ``animation.gif`` or ``animation.mp4`` (``video`` "gif", "mp4", "auto": MP4
    when ffmpeg is there, else GIF; None: none), ``animation.html`` and, with ``frame_at``
    (s), ``animation_<t>s.png``: the recorded row nearest that time. Returns the paths."""
    run = read_run(run_dir, system=system)
    for note in run.notes:  # (what the run's CSV had that is not drawn)
        print(f"note: {note}", file=sys.stderr)
    out = Path(out) if out is not None else run.folder
    out.mkdir(parents=True, exist_ok=True)
    title = f"{run.name} ({run.meta['approach']})" if run.meta.get("approach") else run.name
    if video:
        from .video import ffmpeg_available, write_video

        if video == "auto":
            video = "mp4" if ffmpeg_available() else "gif"
        elif video == "mp4" and not ffmpeg_available():
            raise AnimationError("--mp4: ffmpeg not found on PATH; install ffmpeg or use --gif")
    fr = run_frames(run)
    written = []
    if video:
        written.append(write_video(fr.take(frame_rows(len(fr), video_frames)), out / f"animation.{video}", title,
                                   fps=fps))
    if html:
        from .html import write_html

        written.append(write_html(fr.take(frame_rows(len(fr), html_frames)), out / "animation.html", title))
    if frame_at is not None:
        from .video import write_frame_png

        i = int(np.argmin(np.abs(fr.t - frame_at)))
        written.append(write_frame_png(fr, i, out / f"animation_{fr.t[i]:g}s.png", title))
    return written
