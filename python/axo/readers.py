"""Typed records of every log format axo-ident reads, with numpy arrays in SI units.

Each reader checks the file as the command-line tools do; a problem raises :class:`axo.InputError`
naming the file and line (``err.file``, ``err.line``, ``err.problem``). The arrays are views of the
C++ reader's own storage (no copy).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Dict, List, Optional

from . import _axo

if TYPE_CHECKING:  # numpy is needed for the arrays, not to import the module
    import numpy as np


@dataclass(frozen=True)
class MotorLog:
    """An ESCON motor log: joint-side angle, motor-side velocity (the driver's 5 Hz average), current."""

    path: str
    line: np.ndarray  #: file line of each sample
    time_s: np.ndarray  #: the microcontroller's clock [s]
    angle_joint_rad: np.ndarray  #: joint-side angle [rad]
    velocity_motor_rad_s: np.ndarray  #: motor-side velocity [rad/s]
    current_A: np.ndarray  #: armature current [A]
    angle_unit: str  #: the unit the file was written in ("degrees" or "radians")
    angle_unit_detected: bool  #: detected from the data rather than given


@dataclass(frozen=True)
class KinComExport:
    """A Kin-Com dynamometer export, converted to SI units, with the signed elbow torque."""

    path: str
    subject: str
    exercise: str  #: "flexion" or "extension"
    mode: str
    speed_rad_s: float
    lever_arm_m: float
    line: np.ndarray
    angle_rad: np.ndarray
    velocity_rad_s: np.ndarray
    force_N: np.ndarray
    torque_Nm: np.ndarray  #: signed elbow torque [N m]


@dataclass(frozen=True)
class MyoEmg:
    """A Myo armband's EMG stream: raw int8 counts of its 8 pods."""

    path: str
    line: np.ndarray
    time_s: np.ndarray
    pods: np.ndarray  #: (N, 8) int counts, pod 1..8 in columns 0..7


@dataclass(frozen=True)
class MyoImu:
    """A Myo armband's IMU stream."""

    path: str
    line: np.ndarray
    time_s: np.ndarray
    accel_m_s2: np.ndarray  #: (N, 3) [m/s^2]
    gyro_rad_s: np.ndarray  #: (N, 3) [rad/s]


@dataclass(frozen=True)
class InputLog:
    """The drivers' commands of a motor experiment (PWM duty, enable, direction per channel)."""

    path: str
    line: np.ndarray
    pwm: np.ndarray  #: (N, 2) duty 0..255, channel motor1, motor2
    enabled: np.ndarray  #: (N, 2) 0/1
    positive: np.ndarray  #: (N, 2) 0/1 (dir = 1)


@dataclass(frozen=True)
class ControllerLog:
    """A closed-loop controller log (the thesis's or axo-arm's), per joint (shoulder, elbow)."""

    path: str
    line: np.ndarray
    time_s: np.ndarray
    theta_ref_rad: np.ndarray  #: (N, 2)
    dtheta_ref_rad_s: np.ndarray  #: (N, 2)
    theta_rad: np.ndarray  #: (N, 2)
    dtheta_rad_s: np.ndarray  #: (N, 2)
    pwm: np.ndarray  #: (N, 2)
    events: List[str] = field(default_factory=list)


@dataclass(frozen=True)
class SessionExercise:
    name: str
    role: str  #: "fit" or "validate"
    kincom_path: str
    emg_path: Dict[int, str]
    imu_path: Dict[int, str]
    offset_s: Optional[float]  #: Kin-Com start after band 0's first EMG sample, when known


@dataclass(frozen=True)
class SessionManifest:
    """A wearer's session: the bands and, per exercise, its Kin-Com export and Myo logs."""

    path: str
    folder: str
    subject: str
    lever_arm_m: float
    bands: Dict[int, str]
    exercises: List[SessionExercise]


def read_motor_log(path: str, angle_unit: str = "detect") -> MotorLog:
    """Reads an ESCON motor log; ``angle_unit`` is "detect", "degrees" or "radians"."""
    return MotorLog(**_axo.read_motor_log(str(path), angle_unit))


def read_kincom_export(path: str) -> KinComExport:
    """Reads a Kin-Com export."""
    return KinComExport(**_axo.read_kincom_export(str(path)))


def read_myo_emg(path: str) -> MyoEmg:
    """Reads a Myo EMG log."""
    return MyoEmg(**_axo.read_myo_emg(str(path)))


def read_myo_imu(path: str) -> MyoImu:
    """Reads a Myo IMU log."""
    return MyoImu(**_axo.read_myo_imu(str(path)))


def read_input_log(path: str) -> InputLog:
    """Reads the drivers' input log of a motor experiment."""
    return InputLog(**_axo.read_input_log(str(path)))


def read_controller_log(path: str) -> ControllerLog:
    """Reads a closed-loop controller log (the thesis's format or axo-arm's)."""
    return ControllerLog(**_axo.read_controller_log(str(path)))


def read_session_manifest(path: str) -> SessionManifest:
    """Reads a session manifest (paths resolved against its folder)."""
    d = _axo.read_session_manifest(str(path))
    d["exercises"] = [SessionExercise(**e) for e in d["exercises"]]
    return SessionManifest(**d)
