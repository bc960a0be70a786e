"""The CMC and ROC of several feature sets as PNG figures (matplotlib, Agg backend).

matplotlib is imported when a figure is drawn, not when recognition is imported.
"""

from __future__ import annotations

import os
from collections.abc import Mapping

from gaitrs._atomic import atomic_path
from gaitrs.recognition.evaluation import Scores

__all__ = ["plot_cmc", "plot_roc"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot

    return pyplot


def _save(figure, path: str | os.PathLike[str]) -> None:
    with atomic_path(path) as temporary:
        figure.savefig(temporary, format="png", dpi=120)


def plot_cmc(scores: Mapping[str, Scores], path: str | os.PathLike[str]) -> None:
    """Cumulative match characteristic curves, one per named feature set."""
    pyplot = _pyplot()
    figure, axes = pyplot.subplots(figsize=(5, 4))
    for name, score in scores.items():
        axes.plot(range(1, len(score.cmc) + 1), 100 * score.cmc, marker=".", label=f"{name} (rank-1 {score.rank1:.1%})")
    axes.set(xlabel="rank", ylabel="identification rate (%)", title="CMC, leave-one-out", ylim=(0, 101))
    axes.xaxis.get_major_locator().set_params(integer=True)
    axes.grid(alpha=0.3)
    axes.legend(loc="lower right")
    figure.tight_layout()
    _save(figure, path)
    pyplot.close(figure)


def plot_roc(scores: Mapping[str, Scores], path: str | os.PathLike[str]) -> None:
    """ROC curves (FAR against FRR), one per named feature set, the EER marked on each."""
    pyplot = _pyplot()
    figure, axes = pyplot.subplots(figsize=(5, 4))
    for name, score in scores.items():
        line = axes.plot(100 * score.roc.far, 100 * score.roc.frr, label=f"{name} (EER {score.eer:.1%})")[0]
        axes.plot([100 * score.eer], [100 * score.eer], "o", color=line.get_color())
    axes.plot([0, 100], [0, 100], ":", color="grey", linewidth=0.8)
    axes.set(xlabel="false accept rate (%)", ylabel="false reject rate (%)", title="ROC", xlim=(0, 100), ylim=(0, 100))
    axes.grid(alpha=0.3)
    axes.legend(loc="upper right")
    figure.tight_layout()
    _save(figure, path)
    pyplot.close(figure)
