"""The multi-agent API: a PettingZoo ParallelEnv (and its AEC form) over a gazesim scenario.

``gazesim run`` and a user's training loop step the same env (DESIGN.md "One loop"): each
control tick applies every agent's action (a motor schema and, optionally, a top-down cue for
its own attention), steps the physics, lets the task program advance, and then every agent
perceives the scene and attends through its own :class:`~gazesim.attention.AttentionSystem`.
One timeline row per agent per tick is kept and handed to the runner.

Example
-------
>>> from gazesim.env import parallel_env
>>> env = parallel_env("cup-seriation", condition="gaze")
>>> observations, infos = env.reset(seed=0)
"""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec, parallel_to_aec_wrapper

from gazesim.episode import Episode
from gazesim.scenarios import Scenario, load_scenario, resolve
from gazesim.scenarios.loader import apply_overrides

__all__ = ["GazeSimEnv", "env", "parallel_env", "raw_env"]

log = logging.getLogger(__name__)


class GazeSimEnv(ParallelEnv):
    """A resolved scenario as a PettingZoo ParallelEnv.

    Parameters
    ----------
    scenario
        A resolved scenario (one condition and one seed; see :func:`gazesim.scenarios.resolve`).
    render_mode
        ``None``, ``"rgb_array"`` (a scene camera frame, H×W×3 uint8) or ``"human"`` (streams
        to a rerun viewer where one can be spawned; headless otherwise).
    max_cycles
        Truncate after this many control ticks (PettingZoo's convention). Defaults to the
        scenario's demonstration, settling and imitation time.
    """

    metadata = {
        "name": "gazesim_v0",
        "render_modes": ["human", "rgb_array"],
        "render_fps": 40,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        scenario: Scenario,
        *,
        render_mode: str | None = None,
        max_cycles: int | None = None,
    ) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(
                f"render_mode={render_mode!r}: expected one of {self.metadata['render_modes']} or None"
            )
        if max_cycles is not None and max_cycles <= 0:
            raise ValueError(f"max_cycles={max_cycles}: expected a positive number of ticks")
        self.scenario = scenario
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": scenario.world.control_hz}
        self.episode = Episode(scenario)
        self.possible_agents = list(scenario.agents)
        self.agents: list[str] = []
        self._spaces = {name: self.episode.spaces(name) for name in self.possible_agents}
        timing = scenario.timing
        default_cycles = round(
            (timing.demonstration_s + timing.settle_s + timing.imitation_s) * scenario.world.control_hz
        ) + 1
        self.max_cycles = max_cycles or default_cycles
        self._live = None
        if render_mode == "human":
            self._live = _spawn_viewer(scenario.name)

    # PettingZoo API ---------------------------------------------------------------------------

    def observation_space(self, agent: str):
        return self._spaces[agent].observation

    def action_space(self, agent: str):
        return self._spaces[agent].action

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is None:
            seed = self.scenario.seed if self.scenario.seed is not None else 0
        self.agents = list(self.possible_agents)
        self._cycles = 0
        self.episode.reset(int(seed))
        observations = {a: self.episode.observe(a) for a in self.agents}
        infos = {a: self.episode.info(a) for a in self.agents}
        return observations, infos

    def step(self, actions: dict[str, Any]):
        if not self.agents:
            raise RuntimeError("step() called on a finished episode; call reset() first")
        self.episode.step({a: actions.get(a) for a in self.agents})
        self._cycles += 1
        finished = self.episode.finished
        truncated = self._cycles >= self.max_cycles and not finished
        observations = {a: self.episode.observe(a) for a in self.agents}
        rewards = {a: self.episode.reward(a) for a in self.agents}
        terminations = {a: finished for a in self.agents}
        truncations = {a: truncated for a in self.agents}
        infos = {a: self.episode.info(a) for a in self.agents}
        if self._live is not None:
            self.episode.log_live(self._live)
        if finished or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def render(self):
        if self.render_mode == "rgb_array":
            return self.episode.world.scene_image(320, 240)
        return None

    def state(self) -> np.ndarray:
        """Positions of every object and hand, flattened (for centralised critics)."""
        return self.episode.state()

    def close(self) -> None:
        self.episode.close()

    # gazesim extras --------------------------------------------------------------------------

    @property
    def timeline_rows(self) -> list[tuple]:
        """The rows written so far (see :data:`gazesim.episode.TIMELINE_COLUMNS`)."""
        return self.episode.rows


def _spawn_viewer(name: str):
    """A rerun stream to a spawned viewer, or None where no viewer can be shown."""
    import os

    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        log.info("render_mode='human': no display, running headless")
        return None
    try:
        import rerun as rr

        stream = rr.RecordingStream(f"gazesim/{name}")
        stream.spawn()
        return stream
    except Exception as exc:  # the viewer is optional: say why and run headless
        log.info("render_mode='human': no rerun viewer (%s), running headless", exc)
        return None


def _build(
    scenario: str | Scenario, condition: str | None, seed: int | None, overrides: dict[str, Any]
) -> Scenario:
    base = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    if overrides:
        base = apply_overrides(base, overrides)
    cond = condition or base.condition or base.condition_names()[0]
    return resolve(base, cond, seed if seed is not None else (base.seed or base.seeds[0]))


def parallel_env(
    scenario: str | Scenario = "cup-seriation",
    condition: str | None = None,
    render_mode: str | None = None,
    *,
    seed: int | None = None,
    max_cycles: int | None = None,
    **overrides: Any,
) -> GazeSimEnv:
    """The ParallelEnv of a scenario (a built-in name, a path, or a Scenario).

    ``overrides`` are scenario fields merged in before the condition (e.g.
    ``timing={"demonstration_s": 10}``).

    Raises
    ------
    ScenarioError
        An unknown scenario or condition, or an override that fails validation.
    """
    resolved = _build(scenario, condition, seed, overrides)
    return GazeSimEnv(resolved, render_mode=render_mode, max_cycles=max_cycles)


def raw_env(*args: Any, **kwargs: Any) -> parallel_to_aec_wrapper:
    """The AEC form without PettingZoo's order-enforcing wrapper."""
    return parallel_to_aec_wrapper(parallel_env(*args, **kwargs))


def env(*args: Any, **kwargs: Any):
    """The AEC form (PettingZoo's ``parallel_to_aec``, order enforcing included)."""
    return parallel_to_aec(parallel_env(*args, **kwargs))
