"""Gait recognition from the tracked joint-angle curves (the paper's Sec. 6.4, method.md §6).

One idea per module:

- :mod:`.cycles`: gait cycles found in the hip curves, resampled and phase-aligned; cadence,
  cycle duration and stride length.
- :mod:`.slips`: frames where the tracker slipped, found by a periodic fit and bridged.
- :mod:`.passes`: a tracked sequence (``pose.csv`` rows) split into passes and their cycles.
- :mod:`.distances`: Euclidean and shift-tolerant distances of mean cycles; static distances.
- :mod:`.cohort`: each distance measured against the two sequences' distances to the others.
- :mod:`.fusion`: z-normalized score-level fusion.
- :mod:`.evaluation`: leave-one-out identification (CMC) and verification (ROC, EER).
- :mod:`.api`: the Python API, on arrays or on sequences.
- :mod:`.tracks`: reading track folders (``pose.csv``, ``summary.json``) and labels.
- :mod:`.plots`: CMC and ROC figures.
- :mod:`.command`: ``gaitrs recognize``.
- :mod:`.matfile`, :mod:`.baseline`: MATLAB v5 arrays and the silhouette baseline on real data.
- :mod:`.gallery`, :mod:`.synthetic_tracks`: synthetic subjects from real motion, and track
  folders made from their rendered sequences (the end-to-end experiment).
"""

from gaitrs.recognition.cycles import GaitParameters, cycle_events, gait_parameters, period, resample_cycles
from gaitrs.recognition.evaluation import Scores, cmc, equal_error_rate, evaluate, roc
from gaitrs.recognition.api import SequenceGait, recognize, recognize_arrays, sequence_gait

__all__ = [
    "GaitParameters",
    "Scores",
    "SequenceGait",
    "cmc",
    "cycle_events",
    "equal_error_rate",
    "evaluate",
    "gait_parameters",
    "period",
    "recognize",
    "recognize_arrays",
    "resample_cycles",
    "roc",
    "sequence_gait",
]
