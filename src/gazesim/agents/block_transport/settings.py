"""Settings of block-transport training: the paper's, and small ones for CI."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

Stage = Literal["basic", "IV", "V"]


class TransportSettings(BaseModel):
    """Everything that shapes a trained block-transport model.

    The defaults are Jeong et al.'s (2010) where it gives them (116/70/30 units, tau 4 and 20, 5,000
    BPTT epochs of basic training, 3 x 10^6 map presentations) and this implementation's choices
    elsewhere (10,000 epochs for each slow-only stage; see the package docstring).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    seed: int = 0
    stages: tuple[Stage, ...] = ("basic", "IV", "V")
    basic_actions: tuple[Literal["I", "II", "III"], ...] = ("I", "II", "III")
    positions: tuple[str, ...] | None = Field(
        None, description="restrict every stage to these position strings (e.g. 'CC'); None: the paper's"
    )
    fast: int = Field(70, ge=1)
    slow: int = Field(30, ge=1)
    tau_io: float = Field(2.0, ge=1.0)
    tau_fast: float = Field(4.0, ge=1.0)
    tau_slow: float = Field(20.0, ge=1.0)
    epochs: int = Field(5000, ge=0, description="BPTT epochs of basic training")
    additional_epochs: int = Field(
        10000,
        ge=0,
        description="BPTT epochs of each additional (slow-only) stage: twice the paper's 5,000, because at "
        "5,000 the slow-only fit of IV was still improving (docs/transport.md)",
    )
    lr: float = Field(3e-3, gt=0)
    additional_lr: float = Field(3e-2, gt=0, description="slow-only stages: a tenth of the weights, a larger step")
    clip: float = Field(1.0, ge=0)
    input_noise: float = Field(0.0, ge=0, description="std of the noise on the arm inputs in training, rad")
    init_scale: float = Field(0.1, gt=0)
    som_presentations: int = Field(3_000_000, ge=1)
    readout: bool = True
    step_ticks: int = Field(4, ge=1, description="control ticks (40 Hz) per MTRNN step")
    vigilance: float = Field(0.9, gt=0, le=1)
    threads: int = Field(1, ge=1, description="torch threads in training (fixed: the result may depend on them)")

    @classmethod
    def paper(cls) -> TransportSettings:
        """Jeong et al.'s (2010) settings."""
        return cls()

    @classmethod
    def tiny(cls) -> TransportSettings:
        """Seconds-scale settings for tests: one basic action at one position pair."""
        return cls(
            stages=("basic",),
            basic_actions=("II",),
            positions=("CC",),
            fast=30,
            slow=10,
            epochs=400,
            som_presentations=50_000,
            lr=1e-2,
        )
