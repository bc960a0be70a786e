"""Type stubs of the native module ``gaitrs._native`` (Rust, PyO3)."""


import numpy as np
import numpy.typing as npt

__version__: str
JOINT_NAMES: tuple[str, ...]
"""The ten joint angles in the contract's column order: hip_l, knee_l, ankle_l, hip_r, knee_r,
ankle_r, shoulder_l, elbow_l, shoulder_r, elbow_r."""
PART_NAMES: tuple[str, ...]
"""The 14 parts; part ``PART_NAMES[i]`` has label ``i + 1`` in a label image."""

class BodyModel:
    """Generic proportions scaled to ``stature`` pixels at the walking plane; radii and lateral
    offsets times ``width``. Raises InvalidInputError for NaN or out-of-range values."""

    def __init__(self, stature: float, width: float = 1.0) -> None: ...
    @property
    def stature(self) -> float: ...
    @property
    def width(self) -> float: ...

class Camera:
    """A pinhole camera; focal length defaults to the image diagonal, the principal point to
    the image centre ((width - 1) / 2, (height - 1) / 2)."""

    def __init__(
        self,
        width: int,
        height: int,
        focal: float | None = None,
        cx: float | None = None,
        cy: float | None = None,
    ) -> None: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def focal(self) -> float: ...
    @property
    def cx(self) -> float: ...
    @property
    def cy(self) -> float: ...

class Pose:
    """Pelvis centre (x, y) in image pixels and ten sagittal joint angles in degrees, in the
    contract of method.md §7. Raises InvalidInputError for NaN or an angle outside its range."""

    def __init__(
        self,
        x: float,
        y: float,
        hip_l: float = 0.0,
        knee_l: float = 0.0,
        ankle_l: float = 0.0,
        hip_r: float = 0.0,
        knee_r: float = 0.0,
        ankle_r: float = 0.0,
        shoulder_l: float = 0.0,
        elbow_l: float = 0.0,
        shoulder_r: float = 0.0,
        elbow_r: float = 0.0,
    ) -> None: ...
    x: float
    y: float
    hip_l: float
    knee_l: float
    ankle_l: float
    hip_r: float
    knee_r: float
    ankle_r: float
    shoulder_l: float
    elbow_l: float
    shoulder_r: float
    elbow_r: float
    def to_dict(self) -> dict[str, float]: ...
    def replace(self, **changes: float) -> Pose: ...

def render(
    model: BodyModel, pose: Pose, camera: Camera, direction: int = 1
) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.uint8]]:
    """(mask, labels), uint8 height × width; direction +1 faces image right, -1 image left."""

def landmarks(
    model: BodyModel, pose: Pose, camera: Camera, direction: int = 1
) -> dict[str, tuple[float, float]]:
    """Image points of hip, knee, ankle, heel, toe, shoulder, elbow, wrist, suffixed _l/_r."""

def place_on_floor(model: BodyModel, pose: Pose, camera: Camera, floor_row: float) -> Pose:
    """The pose moved vertically so its lowest point touches the floor at ``floor_row``."""

