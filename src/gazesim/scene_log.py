"""Capture an episode tick by tick for its rerun recording (the runner's side of the sink).

:class:`SceneCapture` reads the world after every control tick (poses of objects, hands and
heads; each agent's eye and per-stimulus saliency) into preallocated lists, and at the end
hands whole series to :class:`gazesim.recording.RunRecorder`, which logs them with
``send_columns``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from gazesim.episode import TIMELINE_COLUMNS, Episode
from gazesim.recording import RunRecorder

__all__ = ["SceneCapture"]


def _static_bodies(episode: Episode) -> list[dict[str, Any]]:
    cfg = episode.scenario.world
    table = cfg.table
    bodies: list[dict[str, Any]] = [
        {"id": "table", "shape": "box", "size": list(table.size), "colour": list(table.colour),
         "position": [0.0, 0.0, table.height - table.size[2] / 2]},
    ]
    for h in cfg.humanoids:
        bodies.append({
            "id": f"{h.name}/torso", "shape": "box",
            "size": [h.torso_depth, h.shoulder_width, h.torso_height], "colour": list(h.body_colour),
            "position": [h.position[0], h.position[1], h.shoulder_height - h.torso_height / 2],
        })
    return bodies


def _moving_bodies(episode: Episode) -> list[dict[str, Any]]:
    cfg = episode.scenario.world
    world = episode.world
    out = []
    for cup in cfg.cups:
        out.append({"id": cup.id, "shape": "cylinder", "size": [cup.radius, cup.height], "colour": list(cup.colour)})
    for block in cfg.blocks:
        out.append({"id": block.id, "shape": "box", "size": list(block.size), "colour": list(block.colour)})
    if cfg.ball is not None:
        out.append({"id": cfg.ball.id, "shape": "sphere", "size": [cfg.ball.radius], "colour": list(cfg.ball.colour)})
    for h in cfg.humanoids:
        for hand in world.humanoid(h.name).hand_ids:
            out.append({"id": hand, "shape": "sphere", "size": [h.hand_size / 2], "colour": list(h.hand_colour)})
        out.append({"id": f"{h.name}/head", "shape": "sphere", "size": [h.head_radius], "colour": list(h.head_colour)})
    for body in out:
        body["moves"] = True
        body["position"] = [0.0, 0.0, 0.0]
    return out


class SceneCapture:
    """Collects what the recording needs, one control tick at a time."""

    def __init__(self, episode: Episode) -> None:
        self.bodies = _moving_bodies(episode)
        self.static = _static_bodies(episode)
        self.objects = [b["id"] for b in self.bodies if b["id"] in episode.objects]
        self.others = [b["id"] for b in self.bodies if b["id"] not in episode.objects]
        self.steps: list[int] = []
        self.times: list[float] = []
        self.positions: list[np.ndarray] = []
        self.rotations: list[np.ndarray] = []
        self.eyes: dict[str, list[np.ndarray]] = {a: [] for a in episode.agents}
        self.saliency: dict[str, list[np.ndarray]] = {a: [] for a in episode.agents}
        self.capture(episode)

    def capture(self, episode: Episode) -> None:
        world = episode.world
        self.steps.append(episode.tick)
        self.times.append(episode.t)
        points = [world.position(o) for o in self.objects]
        for name in self.others:
            agent, _, part = name.partition("/")
            points.append(world.humanoid(agent).head_position() if part == "head" else world.position(name))
        self.positions.append(np.array(points))
        self.rotations.append(np.array([world.orientation(o) for o in self.objects]))
        for name, state in episode.agents.items():
            self.eyes[name].append(world.humanoid(name).eye_pose()[0])
            fix = state.fixation
            n = len(state.spaces.stimuli)
            self.saliency[name].append(fix.saliencies if fix is not None else np.zeros(n))

    def write(self, path: Path, episode: Episode) -> Path:
        """Log everything captured to ``path`` (renamed into place when complete)."""
        times, steps = np.array(self.times), np.array(self.steps)
        positions, rotations = np.stack(self.positions), np.stack(self.rotations)
        timeline = pd.DataFrame(episode.rows, columns=list(TIMELINE_COLUMNS))
        with RunRecorder(path, recording_id=episode.run_id) as recorder:
            recorder.log_scene(self.static + self.bodies)
            for k, body in enumerate(self.objects + self.others):
                quats = rotations[:, k] if k < len(self.objects) else None
                recorder.log_poses(body, times=times, steps=steps, positions=positions[:, k], quaternions=quats)
            for agent, state in episode.agents.items():
                rows = timeline[timeline["agent"] == agent]
                recorder.log_gaze(agent, times=rows["t"].to_numpy(), steps=rows["step"].to_numpy(),
                                  eyes=np.stack(self.eyes[agent]), points=rows[["gaze_x", "gaze_y", "gaze_z"]].to_numpy())
                recorder.log_saliency(agent, times=times, steps=steps, stimuli=list(state.spaces.stimuli),
                                      values=np.stack(self.saliency[agent]))
                recorder.log_targets(agent, times=rows["t"].to_numpy(), steps=rows["step"].to_numpy(), targets=rows["target"].tolist())
            first = timeline[timeline["agent"] == episode.demonstrator]
            recorder.log_phases(times=first["t"].to_numpy(), steps=first["step"].to_numpy(), phases=first["phase"].tolist())
        return path
