"""Left and right kept apart over a run of frames, as :meth:`gaitrs.Tracker.track` gives them.

Where the legs cross, a silhouette cannot tell which is which, and a fit started again from the
key poses takes them either way round; walking can tell, for each joint's angle and velocity run
on smoothly (:mod:`gaitrs._native` ``Labeller``, the Rust crate's ``identity`` module: a
Viterbi over the two labellings of each frame). :class:`LimbIdentity` takes the tracked frames
(:class:`gaitrs.TrackedFrame`, or anything with its ``index``, ``pose`` and ``direction``) in
order and gives them back in order, each frame's legs and arms the way round of least cost over
its run (a run: consecutive frames with a pose in one facing), decided ``lag`` frames behind the
last one taken, so that memory stays bounded however long the run.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator
from typing import Any

from gaitrs._native import Labeller, Pose

__all__ = ["EVIDENCE_WEIGHT", "JUMP_WEIGHT", "LAG", "LIMBS", "LimbIdentity", "exchanged", "keep_apart"]

LAG = 25
"""Frames after which a frame's labelling is decided: a second at 25 frames/s, most of a gait
cycle. Once decided, a frame's labelling holds every later decision to the same path."""

EVIDENCE_WEIGHT = 1000.0
"""Degrees of the limbs' change from frame to frame that one unit of S's rise on exchanging
them counts as (the ``Labeller``'s ``evidence_weight``). On ``benchmarks/foreign_accuracy.py``'s
24 walks (true masks, seeds 0–23; the legs as fitted the wrong way round in 14.1 % of the
frames), with :data:`JUMP_WEIGHT` 4: 500 gave 7.9 %, 1000 6.9 %; with 0.5, 1000 gave 9.1 %,
3000 10.9 %, 200 9.4 %, 50 12.0 %, and 0 (smoothness alone) 26.3 %: the image's evidence of
which leg is in front is what fixes the run's labelling as a whole, smoothness where it
changes."""

JUMP_WEIGHT = 4.0
"""How much a jump (first difference) counts beside a change of velocity (second). Measured as
:data:`EVIDENCE_WEIGHT`: 0.5 gave 9.1 %, 2 7.8 %, 4 6.9 %, 8 6.7 % (the hips' 95th percentile
25.4°, 20.2°, 17.7°, 17.2°)."""

LIMBS: dict[str, tuple[str, ...]] = {"legs": ("hip", "knee", "ankle"), "arms": ("shoulder", "elbow")}
"""The joints of each pair of limbs whose sides may be exchanged."""

LABELLED: tuple[str, ...] = ("legs",)
"""The pairs of limbs whose labelling is chosen over the run: the legs. The arms were measured
and left as fitted: on ``benchmarks/foreign_accuracy.py``'s 24 walks (true masks) the arms the
wrong way round in 31 % of the frames chosen so against 23 % as fitted (the far arm, hidden
behind the torso, is placed by the rhythm from the near one, and S of the arms exchanged says
little about it)."""


def exchanged(pose: Pose, limbs: str) -> Pose:
    """``pose`` with the left and right sides of ``limbs`` (a key of :data:`LIMBS`) exchanged."""
    changes = {}
    for joint in LIMBS[limbs]:
        changes[f"{joint}_l"], changes[f"{joint}_r"] = getattr(pose, f"{joint}_r"), getattr(pose, f"{joint}_l")
    return pose.replace(**changes)


class LimbIdentity:
    """Gives back the frames given to :meth:`add`, in order, with each frame's legs and arms
    the way round that runs most smoothly over its run, decided ``lag`` frames behind;
    :meth:`add` and :meth:`finish` return the frames ready. ``active=False`` passes them
    through as they are."""

    def __init__(self, active: bool = True, lag: int = LAG) -> None:
        self.active = active
        self._held: list[Any] = []
        self._labellers = {limbs: Labeller(limbs, EVIDENCE_WEIGHT, JUMP_WEIGHT, lag) for limbs in LABELLED}
        self._decided: dict[str, list[bool]] = {limbs: [] for limbs in LABELLED}

    def add(self, record: Any) -> list[Any]:
        """Take the next frame; those ready."""
        if not self.active:
            return [record]
        ready = [] if self._continues(record) else self.finish()
        if record.pose is None:
            return [*ready, record]
        self._held.append(record)
        evidence = getattr(record, "evidence", None) or (0.0, 0.0)
        for limbs, labeller in self._labellers.items():
            rise = evidence[list(LIMBS).index(limbs)]
            labeller.push(record.pose, rise)
            self._decided[limbs].extend(labeller.decided())
        return [*ready, *self._ready()]

    def finish(self) -> list[Any]:
        """After the last record (or at the end of a run): the rest of the run."""
        for limbs, labeller in self._labellers.items():
            self._decided[limbs].extend(labeller.finish())
        return self._ready()

    def _continues(self, record: Any) -> bool:
        """Whether ``record`` continues the run held (or there is none)."""
        if not self._held:
            return True
        last = self._held[-1]
        return record.pose is not None and record.index == last.index + 1 and record.direction == last.direction

    def _ready(self) -> list[Any]:
        """The records held whose legs and arms are both decided, put the way round chosen."""
        count = min(len(decided) for decided in self._decided.values())
        out = []
        for i, record in enumerate(self._held[:count]):
            flips = [decided[i] for decided in self._decided.values()]
            if not any(flips):
                out.append(record)
                continue
            pose = record.pose
            for limbs, flip in zip(self._decided, flips):
                pose = exchanged(pose, limbs) if flip else pose
            changes = {"pose": pose}
            if getattr(record, "evidence", None) is not None:  # now of the limbs as they are given
                flipped = dict(zip(self._decided, flips))
                changes["evidence"] = tuple(-rise if flipped.get(limbs) else rise for rise, limbs in zip(record.evidence, LIMBS))
            out.append(dataclasses.replace(record, **changes))
        del self._held[:count]
        for decided in self._decided.values():
            del decided[:count]
        return out


def keep_apart(frames: Iterable[Any], active: bool = True, lag: int = LAG) -> Iterator[Any]:
    """Every frame of ``frames`` through a :class:`LimbIdentity`, in order, as they are ready."""
    identity = LimbIdentity(active, lag)
    try:
        for frame in frames:
            yield from identity.add(frame)
        yield from identity.finish()
    finally:
        close = getattr(frames, "close", None)  # a generator of frames is ended with this one
        if close is not None:
            close()
