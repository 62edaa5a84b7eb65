"""A swirl run directory: trajectories.csv, summary.json, scenario.yaml and events.csv (docs/recording.md).

A run that was killed can end in a half-written line: the readers here leave it out."""
import csv
import io
import json
import math
import os

TRAJECTORY_HEADER = "step,time,id,status"


def body_outline(agent, theta=0.0, arc_points=12):
    """The true outline of an agent that is not a disc, from summary.json's `shape`, as (dx, dy) points about its
    centre, counter-clockwise; None for a disc. Its heading is fixed, or, for a unicycle facing `theta` [rad], the
    shape's heading turned by theta."""
    shape = agent.get("shape")
    if not shape:
        return None
    h = shape.get("heading", 0.0) + (theta if agent.get("model") == "unicycle" else 0.0)
    along, across = (math.cos(h), math.sin(h)), (-math.sin(h), math.cos(h))
    if shape["type"] == "box":
        half_l, half_w = shape["length"] / 2, shape["width"] / 2
        corners = [(-half_l, -half_w), (half_l, -half_w), (half_l, half_w), (-half_l, half_w)]
        return [(u * along[0] + v * across[0], u * along[1] + v * across[1]) for u, v in corners]
    r, half = shape["radius"], shape["length"] / 2
    points = []
    for end, start_angle in ((half, -math.pi / 2), (-half, math.pi / 2)):  # the front cap, then the back one
        for k in range(arc_points + 1):
            t = h + start_angle + math.pi * k / arc_points
            points.append((end * along[0] + r * math.cos(t), end * along[1] + r * math.sin(t)))
    return points


class NotARun(ValueError):
    """A path that is not a swirl run directory, or a file in it that is not swirl's; the message names it."""


def complete_trajectory_text(path):
    """(header, body): the text of trajectories.csv without a half-written last line."""
    with open(path, "rb") as f:
        data = f.read().decode(errors="replace")
    header, _, body = data.partition("\n")
    if not header.startswith(TRAJECTORY_HEADER):
        raise NotARun(f"{path}: not a swirl trajectories.csv (header {header[:40]!r})")
    return header, body[: body.rfind("\n") + 1]


class Run:
    """A run directory read into memory: summary (dict), scenario (dict), rows by agent id (csv
    dicts, read when first asked for) and events (csv dicts)."""

    def __init__(self, path, need=("trajectories.csv", "summary.json", "scenario.yaml")):
        import yaml  # Debian's python3-yaml; only the readers of the scenario need it

        for name in need:
            if not os.path.exists(os.path.join(path, name)):
                raise NotARun(f"{os.path.join(path, name)}: missing; is {path} a swirl run directory?")
        self.path = path
        with open(os.path.join(path, "summary.json")) as f:
            self.summary = json.load(f)
        with open(os.path.join(path, "scenario.yaml")) as f:
            self.scenario = yaml.safe_load(f)
        self.events = []
        if os.path.exists(os.path.join(path, "events.csv")):
            with open(os.path.join(path, "events.csv")) as f:
                self.events = list(csv.DictReader(f))
        self._rows = None

    @property
    def rows(self):
        """{id: [row dicts]} of trajectories.csv, read on first use (a large run's file is large)."""
        if self._rows is None:
            self._rows = {}
            trajectories = os.path.join(self.path, "trajectories.csv")
            if os.path.exists(trajectories):
                header, body = complete_trajectory_text(trajectories)
                for r in csv.DictReader(io.StringIO(header + "\n" + body)):
                    self._rows.setdefault(int(r["id"]), []).append(r)
        return self._rows
