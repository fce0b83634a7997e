"""The imitator: watches the demonstration, then reproduces it with its own strategy.

While the demonstrator acts, the imitator only looks (its attention system follows the
demonstrator's gaze where the condition gives it) and a :class:`~gazesim.agents.interaction.watching.Watcher`
segments what it saw. When the cups have been put back on its side it first parses the scene
for ``scan_s`` ("a desired attentional behavior, which allows the robot to parse all objects
before activating its internal goal", the attention-framework paper (n.d.), section 5), then pursues goals one after
another. Each goal is chosen by the developmental stage (Greenfield et al. 1972, the attention-framework paper (n.d.),
section 2.3):

- ``subassembly``: the recovered sequence, its objects found again through the categorical
  memory (size criterion: structures moved as units);
- ``pot``: several cups into one pot, the cups taken nearest-first so the hand never reaches
  behind a nearer cup (contiguity criterion);
- ``pairing``: a single cup into the nearest larger single cup (proximity criterion).

A goal starts only once the imitator's own attention has selected its acting object (it cues
it top-down); a goal whose object its attention does not single out within
``attend_timeout_s`` is dropped, as in the ``low-gain`` condition.

A ``baseline`` imitator watches with the same eyes but never uses what it saw: ``size-prior``
nests the cups it sees by their perceived size in the canonical order (smallest into the next
larger first, 1→2, 2→3, …), ``random`` in a sub-assembly order drawn from its own stream
(:func:`~gazesim.agents.interaction.program.subassembly_orders`). Against a demonstration drawn
from those orders they recover it at chance, and they report their own program as the one
"recovered", so that the same measures read them.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from gazesim.agents.interaction.demonstrator import PlanExecutor, action, nearer_hand, plan_step
from gazesim.agents.interaction.program import subassembly_orders
from gazesim.agents.interaction.watching import LINK_SHARE, Segment, StableReadings, Watcher
from gazesim.scenarios.schema import Stage, TaskStep
from gazesim.spaces import AgentSpaces, Command, MotorSchema, Part, StimulusKind

__all__ = ["Goal", "ImitatorPolicy"]

Goal = tuple[str, str | None, tuple[float, float] | None]
"""(acting object, target cup / ``"push"`` / ``"hit"`` / None, table point or direction)."""


class ImitatorPolicy:
    """Scripted imitator (see module docstring).

    Parameters
    ----------
    name, demonstrator
        The agents' names.
    spaces
        The imitator's spaces.
    stage
        The developmental stage whose strategy it uses when it reproduces.
    vigilance
        The categorical memory's vigilance.
    reproduce
        False for an imitator that only watches (every imitator but the first): it still
        recovers a sequence from what it saw from its seat, and reports it.
    control_period
        Seconds per control tick.
    min_link_s, link_share
        The precedence link's cut-offs: the least dwell (s) and share of the object gaze an
        action must have had to be recovered (:meth:`~gazesim.agents.interaction.watching.Watcher.recovered`).
    baseline
        ``"none"``: reproduce what was recovered; ``"size-prior"`` or ``"random"``: never use
        it (see the module docstring).
    """

    def __init__(
        self,
        name: str,
        demonstrator: str,
        spaces: AgentSpaces,
        *,
        stage: Stage,
        vigilance: float,
        control_period: float,
        table_half: tuple[float, float],
        reproduce: bool = True,
        scan_s: float = 1.0,
        attend_timeout_s: float = 3.0,
        min_link_s: float = 0.2,
        link_share: float = LINK_SHARE,
        lead_s: float = 0.5,
        baseline: Literal["none", "size-prior", "random"] = "none",
    ) -> None:
        self.name, self.demonstrator, self.spaces = name, demonstrator, spaces
        self.baseline = baseline
        self.stage, self.vigilance, self.period = stage, vigilance, control_period
        self.reproduce, self.scan_s, self.min_link_s = reproduce, scan_s, min_link_s
        self.link_share = link_share
        self.attend_timeout_s = attend_timeout_s
        self.executor = PlanExecutor(name, spaces, table_half=table_half, lead_s=lead_s)
        self.table_half = table_half
        self.reset()

    def reset(self, rng: np.random.Generator | None = None) -> None:
        self.rng = rng
        self.watcher: Watcher | None = None
        self.t = 0.0
        self.imitation_t: float | None = None
        self.goals: list[Goal] | None = None
        self.current: Goal | None = None
        self.completed: list[Goal] = []
        self.recovered: list[Segment] = []
        self.idle_since: float | None = None
        self.waiting_since: float | None = None
        self.unattended: list[Goal] = []
        self.guessed: list[tuple[str, str]] = []
        self.scanned: set[int] = set()
        self.unparsed: set[int] = set()  # objects it looked for while parsing and never read stably
        self.parse_since: float | None = None
        self._last_watched: tuple[float, dict[str, Any]] | None = None

    # watching --------------------------------------------------------------------------------

    def act(self, obs: dict[str, Any], info: dict[str, Any]) -> dict[str, Any]:
        self.t = float(info["t"])
        if self.watcher is None:
            self.watcher = Watcher(self.spaces.stimuli, obs["kinds"], self.demonstrator, vigilance=self.vigilance)
        part = int(obs["part"])
        if part != Part.IMITATION:
            self.watcher.observe(self.t, self.period, obs)  # which takes the tick's stable readings too
            self._last_watched = (self.t, obs)
            return action(self.spaces, table_half=self.table_half)
        if self._last_watched is not None:
            self.watcher.flush(*self._last_watched)
            self._last_watched = None
        self.watcher.stable.update(obs["colours"], obs["sizes"], obs["visible"])
        if not self.reproduce:  # it recovers from its own seat, and leaves the acting to the first imitator
            if self.imitation_t is None:
                self.imitation_t = self.t
                self.recovered = self._recover()
            return action(self.spaces, table_half=self.table_half, finish=True)
        return self._reproduce(obs, info)

    # reproducing -----------------------------------------------------------------------------

    def _reproduce(self, obs: dict[str, Any], info: dict[str, Any]) -> dict[str, Any]:
        if self.imitation_t is None:
            self.imitation_t = self.t
            self.recovered = self._recover()
        if self.t - self.imitation_t < self.scan_s:
            self.scanned |= {i for i in range(len(self.spaces.stimuli)) if obs["visible"][i]}
            return action(self.spaces, table_half=self.table_half)
        if self.goals is None:
            look = self._parse(obs)
            if look is not None:
                return action(self.spaces, look=look, table_half=self.table_half)
            self.goals = self._plan_goals(obs)
        if self.current is not None and not self.executor.done:
            return self.executor.act(info)
        if self.current is not None:
            self.completed.append(self.current)
            self.current = None
        if not self.goals:
            return self._finish(info)
        acting, target, point = self.goals[0]
        fixation = int(obs["fixation"]) - 1
        if fixation < 0 or self.spaces.stimuli[fixation] != acting:  # attend first, then act
            self.waiting_since = self.t if self.waiting_since is None else self.waiting_since
            if self.t - self.waiting_since < self.attend_timeout_s:
                return action(self.spaces, look=acting, table_half=self.table_half)
            self.unattended.append(self.goals.pop(0))  # its attention never singled it out
            self.waiting_since = None
            return action(self.spaces, table_half=self.table_half)
        self.waiting_since = None
        self.goals.pop(0)
        self.current = (acting, target, point)
        hand = nearer_hand(obs, self.spaces, acting)
        if target in ("push", "hit"):
            step = TaskStep(action=target, object=acting, direction=point)
        elif target is not None:
            step = TaskStep(action="place-into", object=acting, target=target)
        else:
            step = TaskStep(action="move", object=acting, to=point)
        self.executor.start(plan_step(step, hand))
        return self.executor.act(info)

    def _parse(self, obs: dict[str, Any]) -> str | None:
        """Before it plans, the object to look at so that it reads it stably (the scene parsed
        object by object, the attention-framework paper (n.d.), section 5), or None when every
        object it saw has a stable reading or was looked for ``attend_timeout_s`` in vain."""
        assert self.stable is not None
        pending = [i for i in self._objects(obs) if i not in self.stable.readings and i not in self.unparsed]
        if not pending:
            return None
        self.parse_since = self.t if self.parse_since is None else self.parse_since
        if self.t - self.parse_since >= self.attend_timeout_s:
            self.unparsed.add(pending[0])
            self.parse_since = None
            return self._parse(obs)
        return self.spaces.stimuli[pending[0]]

    def _reading(self, obs: dict[str, Any], i: int) -> np.ndarray:
        """The categorical memory's input for object ``i``: its last stable reading, else its
        reading now."""
        assert self.stable is not None
        return self.stable.features(i, obs["colours"], obs["sizes"])

    def _recover(self) -> list[Segment]:
        """What it watched, as the segments whose links hold (none for a baseline)."""
        assert self.watcher is not None
        return self.watcher.recovered(self.min_link_s, self.link_share) if self.baseline == "none" else []

    def _finish(self, info: dict[str, Any]) -> dict[str, Any]:
        self.idle_since = self.t if self.idle_since is None else self.idle_since
        done = self.t - self.idle_since >= 0.5
        return action(self.spaces, Command(MotorSchema.IDLE), table_half=self.table_half, finish=done)

    def _objects(self, obs: dict[str, Any]) -> list[int]:
        """The objects seen while parsing the scene (or now)."""
        return [
            i
            for i in range(len(self.spaces.stimuli))
            if int(obs["kinds"][i]) == StimulusKind.OBJECT and (obs["visible"][i] or i in self.scanned)
        ]

    @property
    def stable(self) -> StableReadings | None:
        """Each object's last stable reading, as its watcher keeps them (None before the
        first tick)."""
        return None if self.watcher is None else self.watcher.stable

    def _sizes(self, obs: dict[str, Any]) -> np.ndarray:
        """Every row's size as the imitator knows it: its last stable reading, else now's (under
        acuity a peripheral size is drawn afresh each tick and can reorder the cups)."""
        return np.asarray(obs["sizes"], float) if self.stable is None else self.stable.sizes(obs["sizes"])

    def _cups(self, obs: dict[str, Any]) -> list[int]:
        return [i for i in self._objects(obs) if self.spaces.stimuli[i].startswith("cup")]

    def _plan_goals(self, obs: dict[str, Any]) -> list[Goal]:
        if self.baseline != "none":
            return self.baseline_goals(obs)
        if any(seg.target is None for seg in self.recovered) or self.stage is Stage.SUBASSEMBLY:
            return self._goals_from_memory(obs)
        if self.stage is Stage.POT:
            return self._pot_goals(obs)
        return self._pairing_goals(obs)

    def _goals_from_memory(self, obs: dict[str, Any]) -> list[Goal]:
        """The recovered sequence, each category found again among the visible objects; an
        object that was carried to a place goes to the mirrored place."""
        assert self.watcher is not None
        memory = self.watcher.memory
        by_category: dict[int | None, str] = {}
        for i in self._objects(obs):
            category = memory.classify(self._reading(obs, i))
            if category is not None:
                by_category.setdefault(category, self.spaces.stimuli[i])
        goals: list[Goal] = []
        for seg in self.recovered:
            acting = by_category.get(seg.acting_category)
            if seg.target is None and acting and seg.kind in ("push", "hit"):
                dx, dy = seg.displacement  # mirrored, as the layout is
                goals.append((acting, seg.kind, (-dx, dy)))
                continue
            if seg.target is None and acting and seg.landing is not None:
                goals.append((acting, None, (-seg.landing[0], seg.landing[1])))
                continue
            target = by_category.get(seg.target_category) if seg.target_category is not None else None
            if acting and target and acting != target:
                goals.append((acting, target, None))
        return goals

    def baseline_goals(self, obs: dict[str, Any]) -> list[Goal]:
        """The cups seen, by known size (:meth:`_sizes`), nested each into the next larger in
        the baseline's own order (see the module docstring)."""
        sizes = self._sizes(obs)
        cups = sorted(self._cups(obs), key=lambda i: float(sizes[i]))
        chain = [(self.spaces.stimuli[i], self.spaces.stimuli[j]) for i, j in zip(cups, cups[1:])]
        if not chain:
            return []
        order: tuple[int, ...] = tuple(range(len(chain)))
        if self.baseline == "random":
            if self.rng is None:
                raise ValueError("the random baseline needs its policy stream: call reset(rng) first")
            orders = subassembly_orders(len(chain))
            order = orders[int(self.rng.integers(len(orders)))]
        self.guessed = [chain[k] for k in order]
        return [(acting, target, None) for acting, target in self.guessed]

    def _pot_goals(self, obs: dict[str, Any]) -> list[Goal]:
        """Contiguity: the largest cup is the pot; the others go in nearest-first."""
        cups = self._cups(obs)
        if len(cups) < 2:
            return []
        sizes, positions = self._sizes(obs), obs["positions"]
        pot = max(cups, key=lambda i: float(sizes[i]))
        others = sorted(
            (i for i in cups if i != pot), key=lambda i: float(np.linalg.norm(positions[i] - positions[pot]))
        )
        return [(self.spaces.stimuli[i], self.spaces.stimuli[pot], None) for i in others]

    def _pairing_goals(self, obs: dict[str, Any]) -> list[Goal]:
        """Proximity: each free single cup into the nearest larger free single cup."""
        sizes, positions = self._sizes(obs), obs["positions"]
        free = set(self._cups(obs))
        goals: list[Goal] = []
        for i in sorted(free, key=lambda i: float(sizes[i])):
            if i not in free:
                continue
            larger = [j for j in free if j != i and sizes[j] > sizes[i]]
            if not larger:
                continue
            j = min(larger, key=lambda j: float(np.linalg.norm(positions[j] - positions[i])))
            goals.append((self.spaces.stimuli[i], self.spaces.stimuli[j], None))
            free -= {i, j}
        return goals

    # for the summary -------------------------------------------------------------------------

    def report(self) -> dict[str, Any]:
        """What the imitator recovered and did, for ``summary.json``."""
        segments = self.watcher.segments if self.watcher else []
        recovered = (
            [list(x) for x in self.guessed]
            if self.baseline != "none"
            else [[s.acting, s.target] for s in self.recovered]
        )
        return {
            "stage": self.stage.value,
            "baseline": self.baseline,
            "segments": [
                {
                    "acting": s.acting,
                    "structure": s.structure,
                    "target": s.target,
                    "grasp_t": round(s.grasp_t, 4),
                    "release_t": round(s.release_t, 4),
                    "link_strength": round(s.strength, 4),
                    "link_dwell_s": round(s.dwell, 4),
                }
                for s in segments
            ],
            # a baseline's own program, in the place of what a watching imitator recovered
            "recovered_sequence": recovered,
            "categories": len(self.watcher.memory) if self.watcher else 0,
            "unattended_goals": [[a, t] if p is None else [a, t, list(p)] for a, t, p in self.unattended],
            "executed_goals": [[a, t] if p is None else [a, t, list(p)] for a, t, p in self.completed],
        }
