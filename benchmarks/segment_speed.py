"""Speed of the observation half: decoding, background, silhouette and edges per frame.

Renders a synthetic walk (384×288, a walker 200 px tall, sensor noise and blur) to mp4, then
times, over every frame: decoding (``gaitrs.frames``), each step of the segmenter and the edge
map, and the whole ``Segmenter.__call__``; the LMedS background and the threshold are timed
once per sequence. Prints ms per stage and frames per second. Run: ``python benchmarks/segment_speed.py``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable

import numpy as np

from gaitrs import synth
from gaitrs.background import sample_frames
from gaitrs.edges import edge_map
from gaitrs.frames import open_frames
from gaitrs.silhouette import Segmenter


def per_frame(step: Callable, inputs: list, repeats: int) -> tuple[float, list]:
    """Best of ``repeats`` mean ms per call of ``step`` over ``inputs`` (argument tuples)."""
    best, outputs = float("inf"), []
    for _ in range(repeats):
        start = time.perf_counter()
        outputs = [step(*arguments) for arguments in inputs]
        best = min(best, (time.perf_counter() - start) / len(inputs) * 1e3)
    return best, outputs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        files = synth.write_sequence(folder, synth.Walker(stature=200), synth.Scene())
        source = open_frames(files.video)
        decode, frames = per_frame(lambda: [f.image for f in source], [()], args.repeats)
        images = frames[0]
        decode /= len(images)
        start = time.perf_counter()
        samples = sample_frames(source)
        segmenter = Segmenter.from_frames(samples)
        setup = time.perf_counter() - start
    print(f"{len(images)} frames of {images[0].shape[1]}×{images[0].shape[0]}; background and threshold "
          f"from {len(samples)} frames: {setup * 1e3:.0f} ms once (decoding included)")
    stages = [("decode", decode)]
    changed_ms, changed = per_frame(segmenter.changed, [(i,) for i in images], args.repeats)
    clean_ms, cleaned = per_frame(segmenter.clean, [(c,) for c in changed], args.repeats)
    segmenter.reset()
    select_ms, blobs = per_frame(segmenter.select, [(c,) for c in cleaned], args.repeats)
    shadow_ms, blobs = per_frame(segmenter.suppress_shadows, list(zip(images, blobs)), args.repeats)
    fill_ms, masks = per_frame(segmenter.fill, [(b,) for b in blobs], args.repeats)
    edges_ms, _ = per_frame(edge_map, list(zip(masks, images)), args.repeats)
    stages += [("changed (f > T)", changed_ms), ("open + close", clean_ms), ("walker's blob", select_ms),
               ("shadows", shadow_ms), ("hole filling", fill_ms), ("Sobel edges", edges_ms)]
    segmenter.reset()
    whole_ms, _ = per_frame(segmenter, [(i,) for i in images], args.repeats)
    for name, ms in stages:
        print(f"  {name:<18} {ms:6.3f} ms")
    print(f"  {'segmenter call':<18} {whole_ms:6.3f} ms (steps together)")
    total = decode + whole_ms
    print(f"decode + segment   {total:6.3f} ms/frame = {1e3 / total:.0f} frames/s")


if __name__ == "__main__":
    main()
