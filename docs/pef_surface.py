"""The paper's Fig. 6 on a synthetic frame: the PEF over the global position x and the left
thigh's angle, the other parameters at their true values.

Renders a walker from real motion (gaitrs.synth: textured background, blur, sensor noise),
takes its silhouette and the Sobel edges of the masked frame, and evaluates S around the true
pose, once with the left thigh nearest the camera (walking left) and once farthest (walking
right): on the grid of the Rust test (x ± 5 px, hip ± 15°, top row) and on a wider one
(x ± 8 px, hip ± 30°, bottom row), where the second basin of the legs' left/right ambiguity
shows. Writes docs/figures/pef_surface.png and prints the local minima of each.

    python docs/pef_surface.py          # needs gaitrs installed, and matplotlib
"""

from pathlib import Path

import cv2
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import gaitrs
from gaitrs import synth

OUT = Path(__file__).resolve().parent / "figures" / "pef_surface.png"
NARROW = (np.arange(-5, 6), np.arange(-15, 16))
WIDE = (np.arange(-8, 9), np.arange(-30, 31, 2))


def sobel_edges(image, mask, threshold=40.0):
    """Sobel magnitude of the masked grey frame above a threshold."""
    grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY).astype(np.float32) * (mask > 0)
    magnitude = np.hypot(cv2.Sobel(grey, cv2.CV_32F, 1, 0), cv2.Sobel(grey, cv2.CV_32F, 0, 1))
    return (magnitude > threshold).astype(np.uint8)


def surface(direction, offsets):
    """S on the grid of ``offsets`` (x offsets, hip offsets) for a walker facing ``direction``."""
    x_offsets, thigh_offsets = offsets
    walker = synth.Walker(stature=200, direction=direction, x0=192.0, phase=0.1)
    scene = synth.Scene(seed=4)
    shot = next(synth.render_sequence(walker, scene, frames=1))
    observation = gaitrs.Observation(shot.mask, sobel_edges(shot.image, shot.mask))
    model, camera, truth = gaitrs.BodyModel(walker.stature), scene.camera(), shot.pose
    grid = np.array([
        [observation.evaluate(truth.replace(x=truth.x + dx, hip_l=truth.hip_l + dt), model, camera, direction).score
         for dx in x_offsets]
        for dt in thigh_offsets
    ])
    return grid


def local_minima(grid, offsets):
    """(hip offset, x offset) of the points lower than all their neighbours."""
    x_offsets, thigh_offsets = offsets
    minima = []
    for i in range(grid.shape[0]):
        for j in range(grid.shape[1]):
            block = grid[max(i - 1, 0):i + 2, max(j - 1, 0):j + 2]
            if grid[i, j] == block.min() and (block == grid[i, j]).sum() == 1:
                minima.append((int(thigh_offsets[i]), int(x_offsets[j])))
    return minima


def main():
    figure = plt.figure(figsize=(12, 9))
    for column, (direction, side) in enumerate([(-1, "near"), (1, "far")]):
        for row, offsets in enumerate([NARROW, WIDE]):
            grid = surface(direction, offsets)
            minima = local_minima(grid, offsets)
            print(f"left thigh {side} (direction {direction:+d}), x ±{offsets[0][-1]} px, hip ±{offsets[1][-1]}°: "
                  f"S at truth {grid[len(offsets[1]) // 2, len(offsets[0]) // 2]:.4f}, local minima {minima}")
            xs, ts = np.meshgrid(*offsets)
            title = f"left thigh {side} (walking {'left' if direction < 0 else 'right'}); minima {minima}"
            if row == 0:
                axes = figure.add_subplot(2, 2, column + 1, projection="3d")
                axes.plot_surface(xs, ts, grid, cmap="viridis", linewidth=0, antialiased=True)
                axes.set(xlabel="x offset (px)", ylabel="left hip offset (deg)", zlabel="S")
                axes.set_title(title, fontsize=9)
            else:
                axes = figure.add_subplot(2, 2, column + 3)
                lines = axes.contour(xs, ts, grid, levels=18, cmap="viridis")
                axes.clabel(lines, fontsize=7)
                axes.plot(0, 0, "r+", markersize=12, label="truth")
                for dt, dx in minima:
                    axes.plot(dx, dt, "kx", markersize=9)
                axes.set(xlabel="x offset (px)", ylabel="left hip offset (deg)")
                axes.set_title(title, fontsize=9)
                axes.legend(loc="lower right")
    figure.suptitle("PEF S over global x and the left thigh angle (cf. Ning et al. 2004, Fig. 6); synthetic frame:\n"
                    "walker 200 px, CGM2.3 normal gait, 384x288, blur 0.7 px, noise 3 grey levels; x marks local minima")
    figure.tight_layout()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(OUT, dpi=90)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
