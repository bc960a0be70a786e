"""Type stubs of the native module ``gaitrs._native`` (Rust, PyO3).

Every function and constructor raises ``gaitrs.InvalidInputError`` (a ``ValueError``) for a
value it cannot use (NaN, infinity, out of its range, an array of the wrong dtype or shape, an
integer beyond 64 bits), ``TypeError`` for an argument of the wrong type, and
``gaitrs.InternalError`` (a ``RuntimeError``) for a panic in the Rust code, a bug; never
pyo3's ``PanicException``. Arrays may have any layout (non-contiguous, negative strides).
"""


import numpy as np
import numpy.typing as npt

__version__: str
JOINT_NAMES: tuple[str, ...]
"""The ten joint angles in the contract's column order: hip_l, knee_l, ankle_l, hip_r, knee_r,
ankle_r, shoulder_l, elbow_l, shoulder_r, elbow_r."""
JOINT_MOTION_RANGES: tuple[tuple[float, float], ...]
"""Each joint's range of motion in degrees, (min, max), in JOINT_NAMES order: the tracker keeps
its estimates within it (hip −40…+125, knee −10…+150, ankle −50…+35, shoulder −60…+180, elbow
−5…+150); a Pose may hold more."""
PART_NAMES: tuple[str, ...]
"""The 14 parts; part ``PART_NAMES[i]`` has label ``i + 1`` in a label image."""
STATURE_RANGE: tuple[float, float]
"""The smallest and largest stature of a BodyModel, pixels: (8, 20000)."""

class BodyModel:
    """Generic proportions scaled to ``stature`` pixels at the walking plane; radii times ``width``
    (the head's and the feet's kept; the joints' spacing in depth follows the stature). Raises InvalidInputError for NaN or out-of-range values."""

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

def lowpass(values: npt.NDArray[np.float64], order: int, cutoff: float, rate: float) -> npt.NDArray[np.float64]:
    """``values`` (samples × curves) with each column filtered forward and backward (zero lag)
    by a Butterworth low-pass of ``order`` cut off at ``cutoff`` Hz, sampled ``rate`` times a
    second: scipy's ``sosfiltfilt(butter(order, cutoff, fs=rate, output="sos"), values, axis=0,
    padlen=min(3 * (2 * sections + 1), samples - 1))``. Raises InvalidInputError for an order
    outside 1–16, a cut-off not strictly between 0 and rate / 2, or a value that is not finite."""

def render(
    model: BodyModel, pose: Pose, camera: Camera, direction: int = 1
) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.uint8]]:
    """(mask, labels), uint8 height × width; direction +1 faces image right, -1 image left."""

def draw_label_outline(
    image: npt.NDArray[np.uint8], labels: npt.NDArray[np.uint8], palette: npt.NDArray[np.uint8]
) -> None:
    """Colour, in place, each pixel of ``image`` (uint8 height × width × channels) on the
    outline of ``labels`` (uint8 height × width: each nonzero pixel with a 4-neighbour of
    another label inside the image) with ``palette[label]`` (uint8 labels × channels)."""

def halo_blends(
    inside: npt.NDArray[np.float32], to_core: npt.NDArray[np.float32], labels: npt.NDArray[np.int32],
    image: npt.NDArray[np.uint8], background: npt.NDArray[np.uint8],
    settings: tuple[float, float, float, float, float],
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """(rows, columns), in raster order, of the pixels ``gaitrs.halo.HaloTrim`` drops from a
    crop: ``inside`` (distance to the background), ``to_core`` and ``labels`` (distance to and
    number of the nearest core pixel) height × width, the crop of the frame and of the
    background height × width × 3; ``settings`` (band, core, reach, alpha, min_contrast²)."""

def shadow_pixels(
    image: npt.NDArray[np.uint8], bounds: tuple[npt.NDArray[np.uint8], npt.NDArray[np.uint8]],
    background: npt.NDArray[np.uint8], mask: npt.NDArray[np.uint8], chroma: float,
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """(rows, columns), in raster order, of a crop's pixels on the blob (``mask`` nonzero) that
    ``gaitrs.shadow.ShadowTest`` calls shadow: every channel of ``image`` within ``bounds``
    (low, high levels: its ratio test) and the chromaticity within ``chroma`` of
    ``background``'s; colour crops height × width × 3, the mask height × width."""

def landmarks(
    model: BodyModel, pose: Pose, camera: Camera, direction: int = 1
) -> dict[str, tuple[float, float]]:
    """Image points of hip, knee, ankle, heel, toe, shoulder, elbow, wrist, suffixed _l/_r."""

def place_on_floor(model: BodyModel, pose: Pose, camera: Camera, floor_row: float) -> Pose:
    """The pose moved vertically so its lowest point touches the floor at ``floor_row``."""


class PefConfig:
    """Constants of the pose evaluation function: mu (error cap and search range, px), rho
    (spring clip, px), alpha per limb class and for the whole body (weight of region matching)."""

    def __init__(
        self,
        *,
        mu: float | None = None,
        rho: float | None = None,
        alpha_arm: float | None = None,
        alpha_leg: float | None = None,
        alpha_trunk: float | None = None,
        alpha_body: float | None = None,
    ) -> None: ...
    mu: float
    rho: float
    alpha_arm: float
    alpha_leg: float
    alpha_trunk: float
    alpha_body: float

class PartScore:
    """The PEF of one part (or of the whole body)."""

    score: float
    boundary_error: float
    region_error: float
    force: tuple[float, float]
    boundary_force: tuple[float, float]
    region_force: tuple[float, float]
    boundary_pixels: int
    matched_pixels: int
    area: int

class Evaluation:
    """The PEF of a pose: the whole body's score and errors, and each part's by name."""

    score: float
    boundary_error: float
    region_error: float
    body: PartScore
    parts: dict[str, PartScore]

class Observation:
    """A frame's mask and edge map (uint8 H×W), prepared once (with the GIL released) for
    evaluating many poses, or for tracking (gaitrs.Tracker takes it for a frame)."""

    def __init__(
        self, mask: npt.NDArray[np.uint8], edges: npt.NDArray[np.uint8], config: PefConfig | None = None
    ) -> None: ...
    width: int
    height: int
    foreground_rows: tuple[int, int] | None
    touches_side: bool
    def evaluate(self, pose: Pose, model: BodyModel, camera: Camera, direction: int = 1) -> Evaluation: ...

def evaluate(
    mask: npt.NDArray[np.uint8],
    edges: npt.NDArray[np.uint8],
    pose: Pose,
    model: BodyModel,
    camera: Camera,
    direction: int = 1,
    config: PefConfig | None = None,
) -> Evaluation:
    """The PEF of ``model`` at ``pose`` against one frame's mask and edges."""

def fit_width(
    observations: list[Observation],
    poses: list[Pose],
    directions: list[int],
    stature: float,
    camera: Camera | None = None,
) -> float | None:
    """The width factor whose model of ``stature`` at ``poses`` overlaps the silhouettes best."""

class TrackConfig:
    """The tracker's constants: search radius r (px), Algorithm 1's gamma, epsilon (deg), delta and
    max_iterations (K), the joints' polish (polish_step in deg, polish_rounds),
    whether the far arm follows the walker's rhythm (mirror_far_arm), passes per frame, the failure threshold on S, and the PEF's constants."""

    def __init__(
        self,
        *,
        search_radius: int | None = None,
        gamma: float | None = None,
        epsilon: float | None = None,
        delta: float | None = None,
        max_iterations: int | None = None,
        polish_step: float | None = None,
        polish_rounds: int | None = None,
        mirror_far_arm: bool | None = None,
        passes: int | None = None,
        arm_passes: int | None = None,
        failure_score: float | None = None,
        failure_ratio: float | None = None,
        arm_rhythm: float | None = None,
        cut_rhythm: bool | None = None,
        coverage_weight: float | None = None,
        change_window: float | None = None,
        particles: int | None = None,
        particle_layers: int | None = None,
        particle_spread: float | None = None,
        pef: PefConfig | None = None,
    ) -> None: ...
    search_radius: int
    gamma: float
    epsilon: float
    delta: float
    max_iterations: int
    polish_step: float
    polish_rounds: int
    mirror_far_arm: bool
    passes: int
    arm_passes: int
    failure_score: float
    failure_ratio: float
    arm_rhythm: float
    cut_rhythm: bool
    coverage_weight: float
    change_window: float
    particles: int
    particle_layers: int
    particle_spread: float
    pef: PefConfig

class _Tracker:
    """The native tracker behind gaitrs.Tracker."""

    def __init__(
        self,
        key_poses: list[list[float]],
        model: BodyModel | None = None,
        camera: Camera | None = None,
        config: TrackConfig | None = None,
    ) -> None: ...
    def step(self, mask: npt.NDArray[np.uint8], edges: npt.NDArray[np.uint8]) -> Pose | None: ...
    def step_observation(self, observation: Observation) -> Pose | None: ...
    status: str
    score: float | None
    model: BodyModel | None
    direction: int | None
    evidence: tuple[float, float] | None
    soles: tuple[tuple[float, float, float, float | None], tuple[float, float, float, float | None]] | None
    evaluations: int

class Labeller:
    """Chooses, frame by frame of one run, whether a pose's legs are taken as fitted or with
    their two sides exchanged: the labelling whose hip and knee angles follow the gait cycle
    ``prior`` (rows of ``(hip_l, knee_l, hip_r, knee_r)`` at evenly spaced phases, at least 8)
    with a phase advancing steadily, and which the image's evidence favours; decided ``lag``
    frames behind the last."""

    def __init__(self, prior: list[tuple[float, float, float, float]], evidence_weight: float = ...,
                 observation_weight: float = ..., flip_cost: float = ..., lag: int = ...) -> None: ...
    def push(self, pose: Pose, evidence: float = 0.0, travel: bool | None = None) -> None:
        """The next frame's pose, ``S(legs exchanged) − S(as fitted)`` (0 where unknown) and
        which way the walker travels through the cycle (True forward, False backward, None
        where her motion does not say)."""
    def decided(self) -> list[bool]:
        """The labellings decided since the last call, in frame order (True = exchanged)."""
    def finish(self) -> list[bool]:
        """At the run's end: every labelling not yet decided, in order."""

class Floor:
    """The footprints of one run of frames: each frame's foot standing lower in the silhouette,
    where the model's foot stood still since the frame before. The near foot, nearer the
    camera, stands lower in the image."""

    def __init__(self) -> None: ...
    def push(self, soles: tuple[tuple[float, float, float, float | None], tuple[float, float, float, float | None]] | None,
             direction: int = 1) -> None:
        """The next frame's soles (left, right; ``_Tracker.soles``, None without a pose) and
        its direction (+1 facing image right, whose right side is the near one)."""
    def verdict(self) -> tuple[float, float] | None:
        """``(lower, t)``: pixels the near foot's footprints stand below the far one's, and
        that over its standard error; None until each foot has three."""
    def reset(self) -> None:
        """Forgets the run's footprints."""

def _panic_for_test(message: str, detached: bool = False) -> None:
    """Panics in Rust with ``message`` (with the GIL released if ``detached``): raises
    ``gaitrs.InternalError``. For the test that no panic crosses into Python."""
