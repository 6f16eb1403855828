"""The demo's video: per method, the egocentric camera, the room view and a top-down map side by side, and a
strip below with ρ of the formula on the flight so far; several methods stand in columns of one frame.

Frames are drawn by matplotlib (one figure, its artists updated per step) and encoded by imageio's FFmpeg plugin
(imageio-ffmpeg ships the FFmpeg binary in its wheel) or, for ``.gif``, by Pillow. The file is written beside its
destination under a temporary name and renamed at the end, so an interrupted demo leaves no half-written video.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: the frames go to a file, never to a window

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
from tqdm import tqdm  # noqa: E402

from lvla.demo.flight import Flight  # noqa: E402
from lvla.scenes.model import Warehouse  # noqa: E402

PANEL_INCHES = (9.6, 4.8)  # one method's column at DPI: 960 x 480 px, a multiple of 16 for the H.264 encoder
DPI = 100


@dataclass(frozen=True)
class Views:
    """One flight with what the video shows of it: camera frames per step and ρ so far per step."""

    flight: Flight
    ego: np.ndarray  # (T, R, R, 3) uint8
    room: np.ndarray  # (T, R, R, 3) uint8
    rho: np.ndarray  # (T,)


class _Panel:
    """The artists of one method's column, updated step by step."""

    def __init__(self, fig: plt.Figure, spec, views: Views, warehouse: Warehouse, rate_hz: float) -> None:
        self.v, self.rate = views, rate_hz
        grid = spec.subgridspec(2, 3, height_ratios=(3.0, 1.0), hspace=0.45, wspace=0.08)
        ego_ax, room_ax, self.map = (fig.add_subplot(grid[0, i]) for i in range(3))
        for ax, title in ((ego_ax, "egocentric camera"), (room_ax, "room view")):
            ax.set_axis_off()
            ax.set_title(title, fontsize=8)
        self.ego = ego_ax.imshow(views.ego[0])
        self.room = room_ax.imshow(views.room[0])
        self._draw_map(warehouse)
        self.strip = fig.add_subplot(grid[1, :])
        self._draw_strip()
        self.title = self.strip.text(0.0, 1.06, "", transform=self.strip.transAxes, fontsize=9, fontweight="bold")

    def _draw_map(self, w: Warehouse) -> None:
        ax, flight = self.map, self.v.flight
        lo, hi = np.asarray(w.workspace_lo), np.asarray(w.workspace_hi)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
        ax.set_title("top-down map", fontsize=8)
        for o in w.obstacles:
            ax.add_patch(Rectangle(o.lo[:2], o.hi[0] - o.lo[0], o.hi[1] - o.lo[1], color=o.rgba[:3], alpha=0.55))
        s = w.start_box
        ax.add_patch(Rectangle(s[0, :2], *(s[1, :2] - s[0, :2]), fill=False, ls=":", ec="k", lw=0.8))
        for n, box in enumerate(flight.entry.targets, start=1):
            ax.add_patch(Rectangle(box[0, :2], *(box[1, :2] - box[0, :2]), fill=False, ec="k", lw=1.2))
            centre = box.mean(axis=0)
            ax.text(centre[0], centre[1], str(n), ha="center", va="center", fontsize=8, fontweight="bold")
        (self.path,) = ax.plot([], [], "-", color="tab:blue", lw=1.2)
        (self.chunk,) = ax.plot([], [], ".", color="tab:orange", ms=2.5)
        (self.drone,) = ax.plot([], [], "o", color="magenta", ms=4)

    def _draw_strip(self) -> None:
        ax, rho, flight = self.strip, self.v.rho, self.v.flight
        seconds = np.arange(len(rho)) / self.rate
        ax.set_xlim(0.0, seconds[-1])
        span = max(float(np.abs(rho[np.isfinite(rho)]).max(initial=0.1)), 0.1)
        ax.set_ylim(-1.1 * span, 1.1 * span)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_ylabel("ρ so far (m)", fontsize=7)
        ax.set_xlabel("time (s)", fontsize=7)
        ax.tick_params(labelsize=6)
        for n, step in enumerate(flight.visits(), start=1):
            ax.axvline(step / self.rate, color="tab:green", lw=0.8, ls="--")
            ax.text(step / self.rate, 1.0 * span, f" {n}", color="tab:green", fontsize=7, va="top")
        (self.rho_line,) = ax.plot([], [], color="tab:red", lw=1.2)
        self.cursor = ax.axvline(0.0, color="0.4", lw=0.6)
        self.seconds = seconds

    def animated(self) -> list:
        """The artists that change from frame to frame (drawn over the static background, see :func:`frames`)."""
        return [self.ego, self.room, self.path, self.chunk, self.drone, self.rho_line, self.cursor, self.title]

    def update(self, t: int) -> None:
        v, flight = self.v, self.v.flight
        self.ego.set_data(v.ego[t])
        self.room.set_data(v.room[t])
        self.path.set_data(flight.positions[: t + 1, 0], flight.positions[: t + 1, 1])
        chunk = flight.chunk_at(min(t, len(flight.collisions) - 1))
        self.chunk.set_data(chunk[:, 0], chunk[:, 1])
        self.drone.set_data([flight.positions[t, 0]], [flight.positions[t, 1]])
        self.rho_line.set_data(self.seconds[: t + 1], v.rho[: t + 1])
        self.cursor.set_xdata([self.seconds[t]])
        collided = bool(flight.collisions[:t].any())
        self.title.set_text(
            f"{flight.method}   t = {self.seconds[t]:4.1f} s   ρ so far {v.rho[t]:+.2f} m"
            f"   visits {sum(s <= t for s in flight.visits())}/{len(flight.entry.targets)}"
            + ("   collided" if collided else "")
        )


def _figure(views: Sequence[Views], warehouse: Warehouse, rate_hz: float) -> tuple[plt.Figure, list[_Panel]]:
    fig = plt.figure(figsize=(PANEL_INCHES[0] * len(views), PANEL_INCHES[1]), dpi=DPI)
    grid = fig.add_gridspec(1, len(views), left=0.06, right=0.98, top=0.84, bottom=0.09, wspace=0.12)
    panels = [_Panel(fig, grid[0, i], v, warehouse, rate_hz) for i, v in enumerate(views)]
    entry = views[0].flight.entry
    fig.suptitle(f"“{entry.instruction}”\nφ = {entry.prompt_formula}", fontsize=9, y=0.985)
    return fig, panels


def frames(views: Sequence[Views], warehouse: Warehouse, rate_hz: float, steps: Sequence[int]):
    """Yield the video's RGB frames (H, W, 3) uint8 at ``steps``: the axes, maps and labels are drawn once, and
    each frame redraws only the artists that move over that background (matplotlib's blitting)."""
    fig, panels = _figure(views, warehouse, rate_hz)
    moving = [a for panel in panels for a in panel.animated()]
    for artist in moving:
        artist.set_animated(True)  # left out of the full draw: the background is drawn once
    try:
        fig.canvas.draw()
        background = fig.canvas.copy_from_bbox(fig.bbox)
        for t in steps:
            fig.canvas.restore_region(background)
            for panel in panels:
                panel.update(t)
            for artist in moving:
                fig.draw_artist(artist)
            yield np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    finally:
        plt.close(fig)


def write_video(
    views: Sequence[Views], warehouse: Warehouse, rate_hz: float, out: Path, fps: float, progress: bool = True
) -> int:
    """Write the video to ``out`` (.mp4 through FFmpeg, .gif through Pillow at every other step); returns frames."""
    import imageio.v2 as imageio

    total = len(views[0].rho)
    gif = out.suffix.lower() == ".gif"
    steps = list(range(0, total, 2 if gif else 1))
    # A temporary folder beside the destination, removed whatever happens: FFmpeg may still be finishing its
    # file when an interrupted writer is closed, and cannot recreate it once the folder is gone.
    folder = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent if str(out.parent) else "."))
    tmp = folder / out.name
    try:
        if gif:
            writer = imageio.get_writer(tmp, mode="I", duration=2000.0 / fps, loop=0)
        else:
            writer = imageio.get_writer(
                tmp, fps=fps, codec="libx264", quality=7, macro_block_size=16, ffmpeg_log_level="error"
            )
        with writer:
            bar = tqdm(steps, desc=f"video {out.name}", file=sys.stderr, disable=not progress, unit="frame")
            for frame in frames(views, warehouse, rate_hz, bar):
                writer.append_data(frame)
        os.replace(tmp, out)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return len(steps)
