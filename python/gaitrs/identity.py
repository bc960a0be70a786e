"""Left and right kept apart over a run of frames, as :meth:`gaitrs.Tracker.track` gives them.

Where the legs cross, a silhouette cannot tell which is which, and a fit started again from the
key poses takes them either way round; walking can tell, for walking is a cycle whose phase
advances steadily (:mod:`gaitrs._native` ``Labeller``, the Rust crate's ``identity`` module: a
Viterbi over a hidden gait phase, a labelling and a direction of travel through the cycle, read
against :func:`gait_prior`, the mean of the shipped real gait cycles). A whole run taken the
wrong way round reads the same against the cycle; the floor tells it (the Rust crate's
``footing`` module): the near foot, nearer the camera, stands a few pixels lower in the image
than the far one, and over a run's footprints that shows. :class:`LimbIdentity` takes the
tracked frames (:class:`gaitrs.TrackedFrame`, or anything with its ``index``, ``pose``,
``direction``, ``evidence`` and ``soles``) in order and gives them back in order, each frame's
legs the way round of least cost over its run (a run: consecutive frames with a pose in one
facing), decided ``lag`` frames behind the last one taken, then the run's as a whole by its
footprints, held at most :data:`FLOOR_SECONDS` for their verdict, so that memory stays bounded
however long the run; then each frame's arms the way round that swings them against its legs
(see :data:`LIMBS`).

Measured on ``benchmarks/foreign_accuracy.py``'s 24 walks (true masks): the legs the wrong way
round in 14.1 % of the frames as fitted, 6.9 % with this module's first labelling (the angles'
smoothness and the evidence), 1.2 % with the gait phase (from video 7.6 % against 13.2 %; with
the footprints, later, 5.4 % against 10.2 %, one walk's whole pass put right); on
the real indoor video both passes' hips and knees repeat at her stride more clearly
(autocorrelation 0.57–0.69 forward, 0.35–0.59 backward, against 0.47–0.64 and 0.34–0.48 as
fitted). docs/accuracy.md gives the constants and what else was tried.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator
from functools import cache
from typing import Any

import numpy as np

from gaitrs import gait_cycles
from gaitrs._native import Floor, Labeller, Pose

__all__ = ["ARM_HIPS_APART", "ARM_MARGIN", "ARM_SWING", "ARM_SWING_FRAMES", "CYCLE_SECONDS", "FLOOR_SECONDS", "FLOOR_SURE", "FLOOR_T", "LAG", "LIMBS", "PHASES_PER_FRAME", "TRAVEL_SECONDS", "TRAVEL_SPEED", "LimbIdentity", "Sole",
           "Soles", "exchanged", "gait_prior", "keep_apart"]

Sole = tuple[float, float, float, float | None]
"""One foot of a fitted pose on the image: its sole's first and last column (heel to toe), the
model sole's lowest row, and the silhouette's sole row under it (``None`` where not seen)."""

Soles = tuple[Sole, Sole]
"""A pose's left and right :data:`Sole`."""

LAG = 25
"""Frames after which a frame's labelling is decided: a second at 25 frames/s, most of a gait
cycle. Once decided, a frame's labelling holds every later decision to the same path."""

PHASES_PER_FRAME = 1.45
"""How far the gait phase usually advances in a frame, in the prior's phases: the prior holds
``round(cycle seconds × fps × PHASES_PER_FRAME)`` phases of a 1.1-second cycle, so that the
labeller's steps of 0–3 phases a frame span cadences from a third slower to twice as fast."""

FLOOR_T = 1.0
"""How sure the footprints must be that the foot labelled near is the far one (their verdict's
``t`` at most ``-FLOOR_T``, a stance's footprints counted once) before a run's legs are
exchanged as a whole. On ``benchmarks/foreign_accuracy.py``'s 24 walks, true masks and video,
the 47 runs with a verdict that the labeller gave the right way round had t from −0.2 to +5.0,
the one it gave the wrong way round (walk 5 from video, 91 % of its frames) −1.6."""

FLOOR_SURE = 2.0
"""A run held for its footprints' verdict is given back, as labelled, as soon as they say it is
the right way round this surely (t at least ``FLOOR_SURE``): the files are written while the
walker walks on. No run the labeller gave the wrong way round reached it on the benchmark's
walks."""

FLOOR_SECONDS = 4.0
"""How long a run is held, at most, for its footprints' verdict: a side-view pass of a few
strides; a longer run is judged on its first :data:`FLOOR_SECONDS` and the rest labelled
alike."""

CYCLE_SECONDS = 1.1
"""The gait cycle's usual duration, seconds (about 109 steps a minute)."""

TRAVEL_SECONDS = 0.2
"""Over how long the pelvis's motion tells which way the walker travels through the cycle."""

TRAVEL_SPEED = 0.6
"""Pixels a frame the pelvis must move, over :data:`TRAVEL_SECONDS`, for its motion to say which
way she travels (forward, the way she faces, or backward); slower, the labeller takes either."""

LIMBS: dict[str, tuple[str, ...]] = {"legs": ("hip", "knee", "ankle"), "arms": ("shoulder", "elbow")}
"""The joints of each pair of limbs whose sides may be exchanged. The legs' labelling is chosen
over the run; then each frame's arms the way round that swings them against the legs
(:data:`ARM_SWING`). Relabelled by their own smoothness and the evidence instead, the arms were
the wrong way round in 31 % of ``benchmarks/foreign_accuracy.py``'s frames (true masks) against
23 % as fitted (the far arm, hidden behind the torso, is placed by the rhythm from the near one,
and S of the arms exchanged says little)."""

ARM_SWING = -0.63
"""How the arms swing against the legs before a run shows its own: ``shoulder_l − shoulder_r``
about ``ARM_SWING × (hip_l − hip_r)``, the mean over the shipped gait cycles (−0.42 to −0.87,
correlations −0.94 to −0.98). A run's own ratio is fitted as its frames come, this one held as
:data:`ARM_SWING_FRAMES` frames of a typical swing."""

ARM_SWING_FRAMES = 25
"""How many frames of a typical swing (hips 28° apart, root mean square) :data:`ARM_SWING`
counts for in a run's ratio."""

ARM_HIPS_APART = 15.0
"""Degrees the hips must stand apart for a frame's arms to be judged by the legs' swing: about
the legs' crossing the arms lag the hips, and their swing says nothing."""

ARM_MARGIN = 5.0
"""Degrees by which a frame's arms exchanged must follow the legs' swing more closely than as
fitted before they are exchanged. On ``benchmarks/foreign_accuracy.py``'s 24 walks (the
tracker's fits recorded, labelled again), the arms the wrong way round in 15.9 % of the frames
against 21.4 % as fitted, near / far arm 6.04 / 7.04° against 6.34 / 7.53° (true masks); from
video 22.5 % against 26.3 %, 6.71 / 7.65° against 6.94 / 8.17°. Margins of 3° and 8°, and the
hips 0° or 10° apart, moved these by 0.1° at most."""


def exchanged(pose: Pose, limbs: str) -> Pose:
    """``pose`` with the left and right sides of ``limbs`` (a key of :data:`LIMBS`) exchanged."""
    changes = {}
    for joint in LIMBS[limbs]:
        changes[f"{joint}_l"], changes[f"{joint}_r"] = getattr(pose, f"{joint}_r"), getattr(pose, f"{joint}_l")
    return pose.replace(**changes)


@cache
def gait_prior(fps: float) -> tuple[tuple[float, float, float, float], ...]:
    """The mean of the shipped gait cycles (:mod:`gaitrs.gait_cycles`) as the labeller reads the
    phase against it: ``(hip_l, knee_l, hip_r, knee_r)`` at evenly spaced phases of one cycle,
    as many as :data:`PHASES_PER_FRAME` asks at ``fps`` frames per second (at least 8)."""
    phases = max(8, round(CYCLE_SECONDS * fps * PHASES_PER_FRAME))
    at = np.arange(phases) / phases
    mean = np.mean([gait_cycles.load(name).angles(at) for name in gait_cycles.available()], axis=0)
    columns = [gait_cycles.JOINT_NAMES.index(name) for name in ("hip_l", "knee_l", "hip_r", "knee_r")]
    return tuple(tuple(map(float, row)) for row in mean[:, columns])


class LimbIdentity:
    """Gives back the frames given to :meth:`add`, in order, with each frame's legs the way
    round that follows the gait cycle over its run, decided ``lag`` frames behind, for frames
    at ``fps`` frames per second, then each run as a whole the way round its footprints say
    (:data:`FLOOR_T`; ``floor=False`` leaves that out); :meth:`add` and :meth:`finish` return the
    frames ready. ``active=False`` passes them through as they are."""

    def __init__(self, active: bool = True, lag: int = LAG, fps: float = 25.0, floor: bool = True) -> None:
        self.active = active
        self._held: list[Any] = []
        self._labeller = Labeller(list(gait_prior(fps)), lag=lag)
        self._decided: list[bool] = []
        self._floor = Floor() if floor else None
        self._judging: list[Any] = []  # labelled, awaiting the floor's verdict
        self._hold = max(1, round(FLOOR_SECONDS * fps))
        self._run_exchanged: bool | None = None
        self._swing = _ArmSwing()
        self._span = max(2, round(TRAVEL_SECONDS * fps))
        self._xs: list[float] = []  # the run's last pelvis positions, at most span + 1

    def add(self, record: Any) -> list[Any]:
        """Take the next frame; those ready."""
        if not self.active:
            return [record]
        ready = [] if self._continues(record) else self.finish()
        if record.pose is None:
            return [*ready, record]
        self._held.append(record)
        evidence = getattr(record, "evidence", None)
        self._labeller.push(record.pose, evidence[0] if evidence is not None else 0.0, self._travel(record))
        self._decided.extend(self._labeller.decided())
        return [*ready, *map(self._swing.put, self._ready())]

    def finish(self) -> list[Any]:
        """After the last record (or at the end of a run): the rest of the run."""
        self._decided.extend(self._labeller.finish())
        self._xs.clear()
        out = self._ready()
        if self._run_exchanged is None:
            out.extend(self._judged(self._floor.verdict() if self._floor is not None else None))
        out = [self._swing.put(record) for record in out]
        self._run_exchanged = None
        self._swing = _ArmSwing()
        if self._floor is not None:
            self._floor.reset()
        return out

    def _continues(self, record: Any) -> bool:
        """Whether ``record`` continues the run held (or there is none)."""
        if not self._held:
            return True
        last = self._held[-1]
        return record.pose is not None and record.index == last.index + 1 and record.direction == last.direction

    def _travel(self, record: Any) -> bool | None:
        """Which way the walker travels through the cycle at ``record``: forward where her pelvis
        moved the way she faces over the last :data:`TRAVEL_SECONDS`, backward where the other
        way, ``None`` where it moved too little to say (or too few frames are held)."""
        self._xs.append(record.pose.x)
        if len(self._xs) > self._span + 1:
            self._xs.pop(0)
        moved = self._xs[-1] - self._xs[0]
        if len(self._xs) <= self._span or abs(moved) < TRAVEL_SPEED * (len(self._xs) - 1) or record.direction is None:
            return None
        return (moved > 0) == (record.direction > 0)

    def _ready(self) -> list[Any]:
        """The records held whose legs are decided, put the way round chosen, through the floor."""
        count = len(self._decided)
        labelled = [_exchanged_record(record) if flip else record for record, flip in zip(self._held[:count], self._decided)]
        del self._held[:count]
        self._decided.clear()
        if self._floor is None:
            return labelled
        out = []
        for record in labelled:
            if self._run_exchanged is not None:
                out.append(_exchanged_record(record) if self._run_exchanged else record)
                continue
            self._floor.push(getattr(record, "soles", None), record.direction or 1)
            self._judging.append(record)
            verdict = self._floor.verdict()
            if len(self._judging) >= self._hold or (verdict is not None and verdict[1] >= FLOOR_SURE):
                out.extend(self._judged(verdict))
        return out

    def _judged(self, verdict: tuple[float, float] | None) -> list[Any]:
        """The records awaiting the floor's ``verdict``, the way round it says; the run's later
        records follow it."""
        self._run_exchanged = verdict is not None and verdict[1] <= -FLOOR_T
        out = [_exchanged_record(record) if self._run_exchanged else record for record in self._judging]
        self._judging = []
        return out


class _ArmSwing:
    """A run's arms, each frame's the way round that swings them against its legs: the run's
    ratio of ``shoulder_l − shoulder_r`` to ``hip_l − hip_r`` fitted as its frames come (from
    :data:`ARM_SWING` at first), a frame's arms exchanged where that follows it more closely by
    :data:`ARM_MARGIN`."""

    TYPICAL_SWING = 28.0 ** 2  # hips apart, degrees squared: the prior's weight per frame

    def __init__(self) -> None:
        self._hips = ARM_SWING_FRAMES * self.TYPICAL_SWING  # Σ (hip_l − hip_r)²
        self._both = ARM_SWING * self._hips  # Σ (shoulder_l − shoulder_r)(hip_l − hip_r)

    def put(self, record: Any) -> Any:
        """``record`` with its arms the way round the run's swing says."""
        pose = record.pose
        hips, arms = pose.hip_l - pose.hip_r, pose.shoulder_l - pose.shoulder_r
        swing = self._both / self._hips * hips
        if abs(hips) >= ARM_HIPS_APART and abs(-arms - swing) + ARM_MARGIN < abs(arms - swing):
            record, arms = _exchanged_record(record, "arms"), -arms
        self._hips += hips * hips
        self._both += arms * hips
        return record


def _exchanged_record(record: Any, limbs: str = "legs") -> Any:
    """``record`` with the sides of its ``limbs`` (a key of :data:`LIMBS`) exchanged, and their
    evidence (``(legs, arms)``) with them, and for the legs the soles."""
    changes: dict[str, Any] = {"pose": exchanged(record.pose, limbs)}
    evidence = getattr(record, "evidence", None)
    if evidence is not None:  # now of the limbs as they are given
        which = list(LIMBS).index(limbs)
        changes["evidence"] = tuple(-e if i == which else e for i, e in enumerate(evidence))
    if limbs == "legs" and getattr(record, "soles", None) is not None:
        changes["soles"] = record.soles[::-1]
    return dataclasses.replace(record, **changes)


def keep_apart(frames: Iterable[Any], active: bool = True, lag: int = LAG, fps: float = 25.0,
               floor: bool = True) -> Iterator[Any]:
    """Every frame of ``frames`` through a :class:`LimbIdentity`, in order, as they are ready."""
    identity = LimbIdentity(active, lag, fps, floor)
    try:
        for frame in frames:
            yield from identity.add(frame)
        yield from identity.finish()
    finally:
        close = getattr(frames, "close", None)  # a generator of frames is ended with this one
        if close is not None:
            close()
