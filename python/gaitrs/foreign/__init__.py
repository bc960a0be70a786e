"""Walkers drawn without the tracker's model: a second renderer, to measure accuracy honestly.

Nothing in this package draws with :mod:`gaitrs._native` (its body model, projection or
renderer). Each person gets proportions of their own from anthropometric tables
(:mod:`~gaitrs.foreign.anthropometry`), is moved by real walking motion
(:mod:`~gaitrs.foreign.motion`) through 2-D forward kinematics with its own depth and floor
contact (:mod:`~gaitrs.foreign.kinematics`), is outlined by tapered, bulging polygons
(:mod:`~gaitrs.foreign.shapes`, :mod:`~gaitrs.foreign.figure`), dressed
(:mod:`~gaitrs.foreign.clothes`), painted with soft edges (:mod:`~gaitrs.foreign.paint`) into a
scene with shadow, texture, noise and compression (:mod:`~gaitrs.foreign.scene`), and written
with the true masks and poses (:mod:`~gaitrs.foreign.sequence`).

>>> from gaitrs.foreign import ForeignWalk, render
>>> frames = list(render(ForeignWalk(seed=1, seconds=0.2)))
>>> len(frames), frames[0].pose.knee_r == frames[0].pose.knee_r
(5, True)
"""

from gaitrs.foreign.sequence import RENDERER, ForeignFrame, ForeignWalk, WalkFiles, render, write

__all__ = ["RENDERER", "ForeignFrame", "ForeignWalk", "WalkFiles", "render", "write"]
