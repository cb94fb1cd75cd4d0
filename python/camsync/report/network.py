"""A network's report: every camera's recording on the common clock and the pair graph with
residuals."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..outputs import atomic_write_text
from ..tracks.container import Tracks
from .page import html_page, save_figure

CAPTIONS = {
    "timeline.png": "Every placed camera's recording (and every trajectory log) on the reference camera's clock: "
                    "where the bars overlap the cameras saw the same time. Unplaced cameras are listed in the "
                    "table, not drawn.",
    "graph.png": "The pairs synchronized: green edges are the links the timeline uses, red dotted ones reliable "
                 "links it rejected (they disagree with the rest), grey dashed ones unreliable pairs; each label is "
                 "the link's residual against the timeline, in frames of the pair's second camera.",
}


def figure_timeline(net, cams, out, trajectories=None) -> str:
    """The placed cameras' recordings (and trajectory logs, orange) on the reference camera's
    clock; unplaced ones are listed in the report's table, not drawn at invented places."""
    samples = [c.frames for c in cams] + [t.samples for t in trajectories or []]
    placed = [k for k in range(len(samples)) if k < len(net.rho) and net.reliable[k]]
    fig, ax = plt.subplots(figsize=(11, 0.6 * max(len(placed), 1) + 1.5))
    for row, k in enumerate(placed):
        t = (samples[k] - net.beta[k]) / net.rho[k]  # on the reference camera's clock
        ax.barh(row, t.max() - t.min(), left=t.min(), color="C1" if net.is_trajectory(k) else "C0", height=0.5)
        ax.plot(t, np.full(len(t), row), "|", color="k", ms=4, alpha=0.05)
    ax.set_yticks(range(len(placed)), [net.name(k) for k in placed])
    ax.invert_yaxis()
    unplaced = len(samples) - len(placed)
    ax.set_xlabel(f"frames of the reference camera {net.name(net.reference)}"
                  + (f" ({unplaced} camera(s) unplaced: see the table)" if unplaced else ""))
    ax.set_title("recordings on the common clock")
    return save_figure(fig, out, "timeline.png")


def figure_graph(net, out) -> str:
    """The pair graph: cameras by name around a circle (unplaced ones grey, trajectories square),
    each pair's residual to the timeline on its edge, the labels staggered along the edges so that
    crossing edges do not stack them."""
    n = len(net.rho)
    angles = np.pi / 2 - 2 * np.pi * np.arange(n) / n
    xy = np.column_stack([np.cos(angles), np.sin(angles)])
    fig, ax = plt.subplots(figsize=(8, 8))
    for p in net.pairs:
        (x0, y0), (x1, y1) = xy[p.a], xy[p.b]
        style = dict(color="C2", lw=2) if p.used else dict(color="C3", lw=1, ls=":") if p.result.reliable else \
            dict(color="0.8", lw=1, ls="--")
        ax.plot([x0, x1], [y0, y1], zorder=1, **style)
        if (p.used or p.result.reliable) and np.isfinite(p.residual):
            along = 0.28 + 0.44 * ((3 * p.a + 5 * p.b) % 5) / 4
            ax.text(x0 + along * (x1 - x0), y0 + along * (y1 - y0), f"{p.residual:+.2f}", fontsize=7, ha="center",
                    va="center", zorder=2, bbox=dict(fc="white", ec="none", alpha=0.85, pad=0.5))
    for k, (x, y) in enumerate(xy):
        ax.plot(x, y, "s" if net.is_trajectory(k) else "o", ms=18, color="C0" if net.reliable[k] else "0.7", zorder=3)
        ax.text(x, y, str(k), ha="center", va="center", color="white", fontweight="bold", zorder=4)
        ax.text(1.22 * x, 1.22 * y, net.name(k) + ("" if net.reliable[k] else "\n(unplaced)"), ha="center",
                va="center", fontsize=9, color="k" if net.reliable[k] else "0.45")
    ax.set_title("pairs: green used, red dotted rejected, grey unreliable\n"
                 "labels: residual to the timeline (frames of the pair's second camera; log units for a trajectory)")
    ax.set_xlim(-1.5, 1.5)
    ax.set_ylim(-1.45, 1.45)
    ax.set_aspect("equal")
    ax.axis("off")
    return save_figure(fig, out, "graph.png")


def _placed_row(net, k: int) -> str:
    clock, at = net.clock_mapping(k), net.offset_at_reference(k)
    seconds = "" if clock is None else f", offset {at[1]:+.4f} s at the reference instant, rate {clock[0]:.6f}"
    return f"rho {net.rho[k]:.6f}, beta {net.beta[k]:+.2f}{seconds}"


def write_network_report(out, net, cams, title="camsync: camera network", trajectories=None) -> Path:
    """DIR/report.html for a NetworkResult.

    Parameters
    ----------
    out : str or Path
        The folder (made when missing) of report.html and its PNG figures.
    net : NetworkResult
    cams : list of Tracks
        The cameras' tracks the network was computed from (for the timeline figure).
    title : str
    trajectories : list of Trajectory3D, optional
        The network's trajectory logs, drawn on the timeline too.

    Returns
    -------
    Path
        The report's path.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cams = [Tracks.coerce(c, f"camera {k}") for k, c in enumerate(cams)]
    placed = [k for k in range(len(net.rho)) if net.reliable[k]]
    summary = [(f"{k} {net.name(k)}" + (" (trajectory)" if net.is_trajectory(k) else ""), _placed_row(net, k))
               for k in placed]
    summary += [(f"{k} {net.name(k)}", f"unplaced: {net.unplaced_reason(k)}")
                for k in range(len(net.rho)) if not net.reliable[k]]
    worst = max((e for _, e in net.cycle_errors), default=float("nan"))
    summary.append(("pairs", f"{sum(p.used for p in net.pairs)} used of {len(net.pairs)}; "
                             f"worst cycle error {worst:.2f} frames over {len(net.cycle_errors)} triangles"))
    for p in net.pairs:
        state = "used" if p.used else "reliable, rejected" if p.result.reliable else "unreliable: " + "; ".join(p.result.reasons)
        summary.append((f"pair {p.a}-{p.b}", f"beta {p.result.beta:+.2f}, rho {p.result.rho:.6f}, {state}"))
    images = [figure_timeline(net, cams, out, trajectories), figure_graph(net, out)]
    note = (f"Camera k's frame = rho_k * t + beta_k, t in frames of the reference camera {net.reference} "
            f"({net.name(net.reference)}); a trajectory's time likewise. Placed cameras first, then the unplaced.")
    unplaced = [net.name(k) for k in range(len(net.rho)) if not net.reliable[k]]
    warning = [f"unplaced: {', '.join(unplaced)}"] if unplaced else None
    atomic_write_text(out / "report.html", html_page(title, summary, images, note, warning, captions=CAPTIONS))
    return out / "report.html"
