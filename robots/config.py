"""The robot's description: robots/darko.urdf and the parameters in robots/darko.yaml.

One URDF is loaded by both pybullet and pinocchio, so joint names and order
agree; code looks joints up by name, never by index. The Panda's meshes stay in
pybullet_data and the URDF names them ``package://franka_panda/...``:
pinocchio resolves that with pybullet_data's folder as the package path, and
pybullet, which only looks beside the URDF, gets a copy with the paths
resolved (:func:`pybullet_urdf`).

Every parameter of darko.yaml is checked at load: a missing entry, a wrong type
or a value out of range raises :class:`RobotConfigError` with its name and the
valid range. Nothing here imports pybullet or pinocchio.
"""

from __future__ import annotations

import functools
import hashlib
import math
import os
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from godhs_bt import yaml_lines
from godhs_bt.deps import require
from godhs_bt.errors import GodhsError

PACKAGE_PREFIX = "package://franka_panda/"


class RobotConfigError(GodhsError):
    """A robot parameter file is missing an entry or has one of the wrong type or range."""


@dataclass(frozen=True)
class BaseConfig:
    """The omnidirectional base: joint names, footprint and motion limits."""

    joint_x: str
    joint_y: str
    joint_yaw: str
    footprint_m: tuple[float, float]
    max_speed_mps: float
    max_accel_mps2: float
    max_yaw_rate_radps: float
    max_yaw_accel_radps2: float
    position_tolerance_m: float
    yaw_tolerance_rad: float

    @property
    def joints(self) -> tuple[str, str, str]:
        return (self.joint_x, self.joint_y, self.joint_yaw)


@dataclass(frozen=True)
class ArmConfig:
    """The Panda: its 7 joints in order, speed limits and home configuration."""

    joints: tuple[str, ...]
    max_joint_speed_radps: tuple[float, ...]
    speed_scale: float
    home: tuple[float, ...]
    joint_tolerance_rad: float
    end_effector_frame: str


@dataclass(frozen=True)
class CameraConfig:
    """The wrist camera: frame, image size, field of view and depth range."""

    frame: str
    width_px: int
    height_px: int
    fov: str
    fovs_deg: Mapping[str, tuple[float, float]]
    near_m: float
    far_m: float

    @property
    def fov_deg(self) -> tuple[float, float]:
        """(horizontal, vertical) field of view of the selected ``fov`` [deg]."""
        return self.fovs_deg[self.fov]

    @property
    def intrinsics(self) -> tuple[float, float, float, float]:
        """Pinhole intrinsics (fx, fy, cx, cy) [px] of the selected field of view."""
        hfov, vfov = (math.radians(a) for a in self.fov_deg)
        fx = self.width_px / 2 / math.tan(hfov / 2)
        fy = self.height_px / 2 / math.tan(vfov / 2)
        return fx, fy, self.width_px / 2, self.height_px / 2


@dataclass(frozen=True)
class LidarConfig:
    """The LiDAR: frame, beams, field of view, range and noise."""

    frame: str
    beams: int
    channels: int
    horizontal_fov_deg: float
    vertical_fov_deg: float
    min_range_m: float
    max_range_m: float
    noise_std_m: float
    rate_hz: float


@dataclass(frozen=True)
class SimConfig:
    """Physics step and tree tick period; a tick is a whole number of physics steps."""

    physics_step_s: float
    tick_period_s: float

    @property
    def steps_per_tick(self) -> int:
        return round(self.tick_period_s / self.physics_step_s)


@dataclass(frozen=True)
class RobotConfig:
    """Everything in darko.yaml, checked."""

    urdf: str
    base: BaseConfig
    arm: ArmConfig
    camera: CameraConfig
    lidar: LidarConfig
    sim: SimConfig
    source: str

    @property
    def urdf_path(self) -> Path:
        """The URDF as shipped (mesh paths as ``package://``): what pinocchio loads."""
        return Path(str(resources.files("godhs_bt.robots").joinpath(self.urdf)))


# ---------------------------------------------------------------------------------------------
# Loading and checking
# ---------------------------------------------------------------------------------------------


class _Reader:
    """Reads typed entries from the nested mapping of a parameter file, naming what is wrong."""

    def __init__(self, data: Mapping[str, Any], source: str, prefix: str = "") -> None:
        self.data = data
        self.source = source
        self.prefix = prefix

    def _name(self, key: str) -> str:
        return f"{self.prefix}{key}"

    def _fail(self, key: str, problem: str) -> RobotConfigError:
        line = getattr(self.data, "line_of", lambda k: 0)(key)
        where = f"{self.source}:{line}" if line else self.source
        return RobotConfigError(f"{where}: '{self._name(key)}' {problem}")

    def get(self, key: str) -> Any:
        if key not in self.data:
            raise self._fail(key, "is missing")
        return self.data[key]

    def section(self, key: str) -> _Reader:
        value = self.get(key)
        if not isinstance(value, Mapping):
            raise self._fail(key, "must be a mapping")
        return _Reader(value, self.source, f"{self._name(key)}.")

    def text(self, key: str) -> str:
        value = self.get(key)
        if not isinstance(value, str) or not value:
            raise self._fail(key, f"must be non-empty text, got {value!r}")
        return value

    def number(self, key: str, low: float, high: float, value: Any = None, what: str = "") -> float:
        value = self.get(key) if value is None else value
        valid = f"a number in [{low:g}, {high:g}]"
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self._fail(key, f"{what}must be {valid}, got {value!r}")
        if not (low <= value <= high):  # also refuses NaN
            raise self._fail(key, f"{what}must be {valid}, got {value!r}")
        return float(value)

    def integer(self, key: str, low: int, high: int) -> int:
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or not (low <= value <= high):
            raise self._fail(key, f"must be a whole number in [{low}, {high}], got {value!r}")
        return value

    def numbers(self, key: str, length: int, low: float, high: float) -> tuple[float, ...]:
        value = self.get(key)
        if not isinstance(value, list) or len(value) != length:
            raise self._fail(key, f"must be a list of {length} numbers in [{low:g}, {high:g}], got {value!r}")
        return tuple(self.number(key, low, high, v, what=f"item {i}: ") for i, v in enumerate(value))

    def names(self, key: str, length: int) -> tuple[str, ...]:
        value = self.get(key)
        if not isinstance(value, list) or len(value) != length or not all(isinstance(v, str) for v in value):
            raise self._fail(key, f"must be a list of {length} joint names, got {value!r}")
        return tuple(value)

    def only(self, *keys: str) -> None:
        for key in self.data:
            if key not in keys:
                raise self._fail(str(key), f"is not a parameter here; valid: {', '.join(keys)}")


def default_config_path() -> Path:
    """robots/darko.yaml as installed."""
    return Path(str(resources.files("godhs_bt.robots").joinpath("darko.yaml")))


def load_robot_config(path: str | Path | None = None) -> RobotConfig:
    """Load and check a robot parameter file (the shipped darko.yaml by default).

    Raises:
        RobotConfigError: naming the entry that is missing, mistyped or out of range.
    """
    path = Path(path) if path is not None else default_config_path()
    try:
        stat = path.stat()
    except OSError as exc:
        raise RobotConfigError(f"cannot read robot parameters {path}: {exc}") from None
    # Read once per version of the file: planners and behaviours ask for it on every plan, and
    # parsing it costs milliseconds each time. The config is frozen, so sharing it is safe.
    return _load(str(path), stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=32)
def _load(name: str, mtime_ns: int, size: int) -> RobotConfig:
    path = Path(name)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RobotConfigError(f"cannot read robot parameters {path}: {exc}") from None
    try:
        data = yaml_lines.load(text)
    except yaml_lines.YamlError as exc:
        raise RobotConfigError(f"{path}:{exc.line}: {exc.problem}") from None
    if not isinstance(data, Mapping):
        raise RobotConfigError(f"{path}: robot parameters must be a mapping")
    return parse_robot_config(data, str(path))


def parse_robot_config(data: Mapping[str, Any], source: str = "<robot parameters>") -> RobotConfig:
    """Check a parsed parameter mapping (see :func:`load_robot_config`)."""
    top = _Reader(data, source)
    top.only("urdf", "base", "arm", "camera", "lidar", "sim")

    b = top.section("base")
    b.only(
        "joints", "footprint_m", "max_speed_mps", "max_accel_mps2", "max_yaw_rate_radps",
        "max_yaw_accel_radps2", "position_tolerance_m", "yaw_tolerance_rad",
    )  # fmt: skip
    joints = b.section("joints")
    joints.only("x", "y", "yaw")
    footprint = b.numbers("footprint_m", 2, 0.1, 5.0)
    base = BaseConfig(
        joint_x=joints.text("x"),
        joint_y=joints.text("y"),
        joint_yaw=joints.text("yaw"),
        footprint_m=(footprint[0], footprint[1]),
        max_speed_mps=b.number("max_speed_mps", 0.01, 5.0),
        max_accel_mps2=b.number("max_accel_mps2", 0.01, 20.0),
        max_yaw_rate_radps=b.number("max_yaw_rate_radps", 0.01, 10.0),
        max_yaw_accel_radps2=b.number("max_yaw_accel_radps2", 0.01, 50.0),
        position_tolerance_m=b.number("position_tolerance_m", 0.001, 0.5),
        yaw_tolerance_rad=b.number("yaw_tolerance_rad", 0.001, 0.5),
    )

    a = top.section("arm")
    a.only(
        "joints", "max_joint_speed_radps", "speed_scale", "home", "joint_tolerance_rad", "end_effector_frame"
    )
    arm_joints = a.names("joints", 7)
    arm = ArmConfig(
        joints=arm_joints,
        max_joint_speed_radps=a.numbers("max_joint_speed_radps", 7, 0.01, 10.0),
        speed_scale=a.number("speed_scale", 0.01, 1.0),
        home=a.numbers("home", 7, -math.tau, math.tau),
        joint_tolerance_rad=a.number("joint_tolerance_rad", 1e-4, 0.5),
        end_effector_frame=a.text("end_effector_frame"),
    )

    c = top.section("camera")
    c.only("frame", "width_px", "height_px", "fov", "fovs_deg", "near_m", "far_m")
    fovs_reader = c.section("fovs_deg")
    fovs = {str(name): fovs_reader.numbers(str(name), 2, 1.0, 170.0) for name in fovs_reader.data}
    fov = c.text("fov")
    if fov not in fovs:
        raise c._fail("fov", f"must name one of camera.fovs_deg ({', '.join(fovs)}), got {fov!r}")
    near = c.number("near_m", 0.001, 10.0)
    far = c.number("far_m", 0.01, 1000.0)
    if far <= near:
        raise c._fail("far_m", f"must be more than camera.near_m ({near:g}), got {far:g}")
    camera = CameraConfig(
        frame=c.text("frame"),
        width_px=c.integer("width_px", 8, 4096),
        height_px=c.integer("height_px", 8, 4096),
        fov=fov,
        fovs_deg={name: (v[0], v[1]) for name, v in fovs.items()},
        near_m=near,
        far_m=far,
    )

    lr = top.section("lidar")
    lr.only(
        "frame", "beams", "channels", "horizontal_fov_deg", "vertical_fov_deg", "min_range_m",
        "max_range_m", "noise_std_m", "rate_hz",
    )  # fmt: skip
    min_range = lr.number("min_range_m", 0.0, 10.0)
    max_range = lr.number("max_range_m", 0.1, 500.0)
    if max_range <= min_range:
        raise lr._fail(
            "max_range_m", f"must be more than lidar.min_range_m ({min_range:g}), got {max_range:g}"
        )
    lidar = LidarConfig(
        frame=lr.text("frame"),
        beams=lr.integer("beams", 1, 8192),
        channels=lr.integer("channels", 1, 128),
        horizontal_fov_deg=lr.number("horizontal_fov_deg", 1.0, 360.0),
        vertical_fov_deg=lr.number("vertical_fov_deg", 0.0, 180.0),
        min_range_m=min_range,
        max_range_m=max_range,
        noise_std_m=lr.number("noise_std_m", 0.0, 1.0),
        rate_hz=lr.number("rate_hz", 0.1, 100.0),
    )

    s = top.section("sim")
    s.only("physics_step_s", "tick_period_s")
    sim = SimConfig(
        physics_step_s=s.number("physics_step_s", 1e-4, 0.05),
        tick_period_s=s.number("tick_period_s", 1e-3, 5.0),
    )
    ratio = sim.tick_period_s / sim.physics_step_s
    if abs(ratio - round(ratio)) > 1e-6 * ratio or round(ratio) < 1:
        raise s._fail(
            "tick_period_s",
            f"must be a whole number of physics steps ({sim.physics_step_s:g} s), got {sim.tick_period_s:g}",
        )

    return RobotConfig(
        urdf=top.text("urdf"), base=base, arm=arm, camera=camera, lidar=lidar, sim=sim, source=source
    )


# ---------------------------------------------------------------------------------------------
# The URDF for each consumer
# ---------------------------------------------------------------------------------------------


def package_dirs() -> list[str]:
    """Where ``package://`` paths of the URDF resolve: pybullet_data's folder."""
    return [str(require("pybullet_data").getDataPath())]


def pybullet_urdf(config: RobotConfig, collision_visuals: bool = False) -> Path:
    """A copy of the URDF with mesh paths made absolute, for pybullet (which only looks beside it).

    The copy lives in the temporary folder under a name derived from its content, so it is
    written once per URDF and install.

    Args:
        config: the robot parameters naming the URDF.
        collision_visuals: draw the links with their collision meshes. TinyRenderer (the
            headless renderer) transforms every triangle of every visual shape for each frame,
            and the Panda's visual meshes (about 1 MB each) cost two thirds of a 320 x 240
            frame; its collision hulls look coarser and cost a fraction. The links, their
            poses, collisions and segmentation IDs are the same either way.
    """
    data_dir = package_dirs()[0]
    text = config.urdf_path.read_text(encoding="utf-8")
    if collision_visuals:
        text = text.replace(PACKAGE_PREFIX + "meshes/visual/", PACKAGE_PREFIX + "meshes/collision/")
    text = text.replace(PACKAGE_PREFIX, str(Path(data_dir) / "franka_panda") + "/")
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
    target = Path(tempfile.gettempdir()) / f"godhs_bt-{digest}" / Path(config.urdf).name
    if not target.exists():
        target.parent.mkdir(parents=True, exist_ok=True)
        partial = target.with_suffix(f".{os.getpid()}.tmp")
        partial.write_text(text, encoding="utf-8")
        os.replace(partial, target)  # atomic, so concurrent worlds never read half a file
    return target
