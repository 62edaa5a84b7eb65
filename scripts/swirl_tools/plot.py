"""scripts/plot RUN_DIR: pictures of a swirl run, like the paper's figures.

Writes into RUN_DIR:
  frames.svg, frames.png     snapshots: discs, sensing rings, target zones T_i, obstacles and trails, the time on
                             each frame, failed agents crossed out (3-D runs: the x-y and x-z projections)
  curvature.svg/.png         curvature along each path against arc length (figure 15)
  crf.svg/.png               the CRF magnitude |ucr + uct| against time (figure 14)
  frames.json                where each agent's disc centre is drawn in frames.png, in pixels, with its colour
Uses Debian's python3-matplotlib and python3-yaml.
"""
import argparse
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402

import swirl_tools  # noqa: E402
from swirl_tools.runs import NotARun, Run, body_outline  # noqa: E402

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2", "#bcbd22",
           "#7f7f7f"]


def fail(message):
    swirl_tools.fail("plot", message)


def colour(i):
    return COLOURS[i % len(COLOURS)]


def draw_obstacles(ax, scenario, axes):
    a, b = axes
    for o in scenario.get("obstacles") or []:
        kind = o["type"]
        if kind in ("circle", "sphere"):
            c = o["center"] + [0.0] * (3 - len(o["center"]))
            ax.add_patch(Circle((c[a], c[b]), o["radius"], color="0.6", zorder=1))
        elif kind == "box":
            lo = o["min"] + [-1.0] * (3 - len(o["min"]))
            hi = o["max"] + [1.0] * (3 - len(o["max"]))
            ax.add_patch(Rectangle((lo[a], lo[b]), hi[a] - lo[a], hi[b] - lo[b], color="0.6", zorder=1))
        elif kind == "polygon":
            ax.add_patch(Polygon([(v[0], v[1]) for v in o["vertices"]], color="0.6", zorder=1))
        elif kind == "wall":
            p = o["point"] + [0.0] * (3 - len(o["point"]))
            n = o["normal"] + [0.0] * (3 - len(o["normal"]))
            if abs(n[a]) < 1e-12 and abs(n[b]) < 1e-12:
                continue
            # Shade the obstacle side of the wall across the view.
            big = 1e3
            t = (-n[b], n[a])
            norm = math.hypot(*t)
            t = (t[0] / norm, t[1] / norm)
            nn = (n[a] / math.hypot(n[a], n[b]), n[b] / math.hypot(n[a], n[b]))
            q = (p[a], p[b])
            pts = [(q[0] + big * t[0], q[1] + big * t[1]), (q[0] - big * t[0], q[1] - big * t[1]),
                   (q[0] - big * t[0] - big * nn[0], q[1] - big * t[1] - big * nn[1]),
                   (q[0] + big * t[0] - big * nn[0], q[1] + big * t[1] - big * nn[1])]
            ax.add_patch(Polygon(pts, color="0.6", zorder=1))


def frame_steps(rows, count):
    steps = sorted({int(r["step"]) for rs in rows.values() for r in rs})
    if len(steps) <= count:
        return steps
    return [steps[round(k * (len(steps) - 1) / (count - 1))] for k in range(count)]


def draw_goal(ax, info, i, a, b):
    """A constant purpose field's goal is the finish plane through C_i, normal to the flow; a point goal has its
    target zone T_i."""
    finish = info.get("finish_direction") or [0, 0, 0]
    g = info.get("goal")
    if g and any(finish):
        t = (-finish[b], finish[a])
        if math.hypot(*t) > 0:
            ax.plot([g[a] - 1e3 * t[0], g[a] + 1e3 * t[0]], [g[b] - 1e3 * t[1], g[b] + 1e3 * t[1]],
                    ls="--", lw=0.6, color="0.3", zorder=2)
    elif g and info.get("target_radius"):
        ax.add_patch(Circle((g[a], g[b]), info["target_radius"], fill=False, ls="--", lw=0.6, color=colour(i), zorder=2))


def draw_disc(ax, info, i, x, y, failed, heading=None):
    """The body (its disc, or a capsule's or a box's true outline), its sensing ring and its id; a unicycle's heading as a notch from the centre to the rim; a failed
    agent crossed out."""
    ax.add_patch(Circle((x, y), info["radius"] + info["sensing_range"], color=colour(i), alpha=0.12, lw=0, zorder=3))
    outline = body_outline(info, heading or 0.0)
    if outline:  # a capsule or a box, drawn as it is
        ax.add_patch(Polygon([(x + dx, y + dy) for dx, dy in outline], closed=True, color=colour(i), zorder=4))
    else:
        ax.add_patch(Circle((x, y), info["radius"], color=colour(i), zorder=4))
    if heading is not None:
        r = info["radius"]
        ax.plot([x, x + r * math.cos(heading)], [y, y + r * math.sin(heading)], color="white", lw=1.2, zorder=5,
                solid_capstyle="butt")
    ax.text(x, y + info["radius"] * 1.05, str(i), fontsize=6, ha="center", va="bottom", zorder=6, clip_on=True)
    if failed:
        s = info["radius"] * 0.8
        ax.plot([x - s, x + s], [y - s, y + s], color="k", lw=2, zorder=5)
        ax.plot([x - s, x + s], [y + s, y - s], color="k", lw=2, zorder=5)


class Frames:
    """The snapshots figure: a panel per frame (and per projection in 3-D), and where each disc is drawn."""

    def __init__(self, run, count):
        self.run = run
        self.params = {a["id"]: a for a in run.summary["agents"] if a["status"] != "rejected"}
        self.dim = run.summary.get("dimension", 2)
        self.views = [(0, 1)] if self.dim == 2 else [(0, 1), (0, 2)]
        self.failed_at = {int(e["id"]): int(e["step"]) for e in run.events if e.get("event") == "fail"}
        self.steps = frame_steps(run.rows, count)
        self.by_step = {i: {int(r["step"]): r for r in rs} for i, rs in run.rows.items()}
        ws = run.scenario.get("workspace", {"min": [-10] * self.dim, "max": [10] * self.dim})
        self.lo, self.hi = ws["min"] + [0.0] * (3 - self.dim), ws["max"] + [0.0] * (3 - self.dim)
        self.marks = []

    def draw(self):
        aspect = (self.hi[1] - self.lo[1] + 2) / (self.hi[0] - self.lo[0] + 2) if self.dim == 2 else 1.0
        cols = min(3 if aspect > 0.4 else 1, len(self.steps))  # a long road reads best as a column of frames
        nrows = math.ceil(len(self.steps) / cols) * len(self.views)
        panel = 4.2 if cols > 1 else 9.0
        fig, axs = plt.subplots(nrows, cols, figsize=(panel * cols, max(1.6, panel * aspect + 0.5) * nrows),
                                squeeze=False, dpi=100)
        for k, step in enumerate(self.steps):
            for v, (a, b) in enumerate(self.views):
                self.panel(axs[(k // cols) * len(self.views) + v][k % cols], k, step, a, b)
        for extra in range(len(self.steps), (nrows // len(self.views)) * cols):
            for v in range(len(self.views)):
                axs[(extra // cols) * len(self.views) + v][extra % cols].axis("off")
        agents = self.run.summary["agents"]
        fates = {s: sum(1 for a in agents if a["status"] == s) for s in {a["status"] for a in agents}}
        fig.suptitle(f"{self.run.summary['scenario']}: " + ", ".join(f"{n} {s}" for s, n in sorted(fates.items())),
                     fontsize=10)
        fig.tight_layout(rect=(0, 0, 1, 0.97))
        return fig

    def panel(self, ax, k, step, a, b):
        ax.set_xlim(self.lo[a] - 1, self.hi[a] + 1)
        ax.set_ylim(self.lo[b] - 1, self.hi[b] + 1)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        draw_obstacles(ax, self.run.scenario, (a, b))
        time_label = None
        for i, rs in sorted(self.run.rows.items()):
            r = self.by_step[i].get(step)
            trail = [(float(q["xyz"[a]]), float(q["xyz"[b]])) for q in rs if int(q["step"]) <= step]
            if trail:
                ax.plot([t[0] for t in trail], [t[1] for t in trail], color=colour(i), lw=0.8, zorder=2)
            info = self.params.get(i, {"radius": 1.0, "sensing_range": 0.0, "target_radius": 0.0, "goal": None})
            draw_goal(ax, info, i, a, b)
            if r is None:
                continue
            time_label = float(r["time"])
            x, y = float(r["xyz"[a]]), float(r["xyz"[b]])
            failed = i in self.failed_at and step >= self.failed_at[i]
            heading = float(r["theta"]) if info.get("model") == "unicycle" and "theta" in r and a + b == 1 else None
            draw_disc(ax, info, i, x, y, failed, heading)
            self.marks.append({"frame": k, "view": "xyz"[a] + "xyz"[b], "id": i, "step": step, "x": x, "y": y,
                               "colour": colour(i), "ax": ax, "failed": failed})
        if time_label is not None:
            ax.set_title(f"t = {time_label:.2f} s" + ("" if self.dim == 2 else f"  ({'xyz'[a]}-{'xyz'[b]})"),
                         fontsize=9)

    def write_positions(self, fig, path):
        """Where the discs are in the PNG: pixel (column, row from the top)."""
        width, height = fig.canvas.get_width_height()
        where = []
        for m in self.marks:
            px, py = m["ax"].transData.transform((m["x"], m["y"]))
            (x0, x1), (y0, y1) = m["ax"].get_xlim(), m["ax"].get_ylim()
            where.append({k: m[k] for k in ("frame", "view", "id", "step", "x", "y", "colour", "failed")} |
                         {"px": float(px), "py": float(height - py),
                          "in_view": bool(x0 < m["x"] < x1 and y0 < m["y"] < y1)})
        with open(path, "w") as f:
            json.dump({"width": width, "height": height, "discs": where}, f, indent=1)


def curvature_along(rs, min_step):
    """(arc length, curvature) along one path: the turn between successive steps over their mean length, where
    both steps are at least min_step long."""
    pts = [[float(r[c]) for c in "xyz"] for r in rs]
    s_along, kappa, s = [], [], 0.0
    for k in range(1, len(pts) - 1):
        d1 = [pts[k][j] - pts[k - 1][j] for j in range(3)]
        d2 = [pts[k + 1][j] - pts[k][j] for j in range(3)]
        l1, l2 = math.sqrt(sum(c * c for c in d1)), math.sqrt(sum(c * c for c in d2))
        s += l1
        if l1 < min_step or l2 < min_step:
            continue
        cross = [d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2], d1[0] * d2[1] - d1[1] * d2[0]]
        turn = math.atan2(math.sqrt(sum(c * c for c in cross)), sum(x * y for x, y in zip(d1, d2)))
        s_along.append(s)
        kappa.append(turn / (0.5 * (l1 + l2)))
    return s_along, kappa


def line_figures(run, out):
    """Curvature along the path (figure 15) and CRF activity (figure 14)."""
    fig_k, ax_k = plt.subplots(figsize=(6, 3.5), dpi=100)
    fig_c, ax_c = plt.subplots(figsize=(6, 3.5), dpi=100)
    min_speed = (run.scenario.get("run") or {}).get("curvature_min_speed", 0.01)
    for i, rs in sorted(run.rows.items()):
        ax_k.plot(*curvature_along(rs, min_speed * run.summary["dt"]), color=colour(i), lw=0.9, label=f"D{i}")
        t = [float(r["time"]) for r in rs]
        crf = [math.sqrt(sum((float(r["ucr" + c]) + float(r["uct" + c])) ** 2 for c in "xyz")) for r in rs]
        ax_c.plot(t, crf, color=colour(i), lw=0.9, label=f"D{i}")
    ax_k.set_xlabel("arc length s [m]")
    ax_k.set_ylabel("curvature [1/m]")
    ax_k.set_title(f"{run.summary['scenario']}: curvature along the path", fontsize=10)
    ax_c.set_xlabel("time [s]")
    ax_c.set_ylabel("|ucr + uct| [m/s]")
    ax_c.set_title(f"{run.summary['scenario']}: CRF activity", fontsize=10)
    for fig_, ax_, name in ((fig_k, ax_k, "curvature"), (fig_c, ax_c, "crf")):
        if len(run.rows) <= 10:
            ax_.legend(fontsize=7)
        fig_.tight_layout()
        for ext in ("svg", "png"):
            out[f"{name}.{ext}"] = os.path.join(run.path, f"{name}.{ext}")
            fig_.savefig(out[f"{name}.{ext}"])
        plt.close(fig_)


def main():
    p = argparse.ArgumentParser(prog="plot", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run")
    p.add_argument("--frames", type=int, default=6, help="how many snapshots (default 6)")
    args = p.parse_args()
    if args.frames < 1:
        fail(f"--frames {args.frames}: must be >= 1")
    try:
        run = Run(args.run)
    except NotARun as e:
        fail(str(e))
    frames = Frames(run, args.frames)
    fig = frames.draw()
    out = {}
    for ext in ("svg", "png"):
        out["frames." + ext] = os.path.join(args.run, "frames." + ext)
        fig.savefig(out["frames." + ext])
    frames.write_positions(fig, os.path.join(args.run, "frames.json"))
    plt.close(fig)
    line_figures(run, out)
    print("pictures: " + " ".join(out[k] for k in sorted(out)))
    return 0
