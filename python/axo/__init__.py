"""axo: axo-ident's identification and runtime for the AXO-arm exoskeleton, from Python.

The same C++ core as the command-line tools (``axo-fit-motor``, ``axo-fit-muscle``,
``axo-validate``, ``axo-arm``), with numpy arrays in and out:

* readers: :func:`read_motor_log`, :func:`read_kincom_export`, :func:`read_myo_emg`,
  :func:`read_myo_imu`, :func:`read_input_log`, :func:`read_controller_log`,
  :func:`read_session_manifest` (typed records, SI units; bad input raises :class:`InputError`);
* fits: :func:`fit_motor_joint`, :func:`fit_motor_arm`, :func:`calibrate_muscles` (the commands'
  options, a ``progress`` callback, Ctrl-C raises KeyboardInterrupt), each returning the pack as
  a dict and, per record, ``measured``, ``modelled`` and ``residual`` series. The callback
  receives :class:`Progress` objects: ``kind`` "message" for each line the command prints
  (``text``), "progress" for each update of a progress meter, with the figures the command's
  progress line shows (``phase``, ``done``, ``budget``, ``units``, ``status``,
  ``best_objective``, ``rate_per_s``, ``elapsed_s``, ``remaining_s``), at its rate (at most two a
  second per meter); ``str()`` of either is its text;
* :func:`validate` (the report's figures and series), :func:`load_pack`, :func:`verify_pack`,
  :func:`seal_pack`;
* models: :func:`friction_current`, :func:`friction_torque`, :func:`simulate_joint`,
  :func:`simulate_arm`, :func:`emg_envelope`, :func:`muscle_torque`, and the runtime's
  :class:`TorqueEstimator` and :class:`ComputedTorqueController` (the code that runs on the arm).

Units are in the names: ``time_s``, ``current_A``, ``velocity_motor_rad_s``, ``torque_Nm``.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, List, Optional, Sequence

from . import _axo
from ._axo import (  # noqa: F401  (re-exported)
    ComputedTorqueController,
    InputError,
    PackError,
    Progress,
    TorqueEstimator,
    emg_envelope,
    friction_current,
    friction_torque,
    muscle_torque,
    simulate_arm,
    simulate_joint,
)
from .readers import (  # noqa: F401
    ControllerLog,
    InputLog,
    KinComExport,
    MotorLog,
    MyoEmg,
    MyoImu,
    SessionExercise,
    SessionManifest,
    read_controller_log,
    read_input_log,
    read_kincom_export,
    read_motor_log,
    read_myo_emg,
    read_myo_imu,
    read_session_manifest,
)

__version__: str = _axo.__version__
git_revision: str = _axo.git_revision
pack_format: str = _axo.pack_format
pack_version: int = _axo.pack_version

ProgressCallback = Optional[Callable[[Progress], Any]]


def fit_motor_joint(joint: str, fit_logs: Sequence[str], validate_logs: Sequence[str] = (),
                    method: str = "auto", one_stage: bool = True, check_joint: bool = True,
                    screen: bool = True, config: str = "",
                    progress: ProgressCallback = None) -> Dict[str, Any]:
    """Fits one joint's friction and motor constants, as ``axo-fit-motor joint`` does.

    ``joint`` is "shoulder" or "elbow"; logs may carry ``@START:END`` windows; ``method`` is
    "auto" (the better-validating fit), "one-stage" or "two-stage"; ``config`` a JSON file merged
    over configs/fit-motor.json. Returns ``{"pack": dict, "summary": str, "records": [...]}``
    where each record (a fit log re-simulated with the pack) has ``name``, ``unit``, ``nmse``,
    ``rms``, ``time_s``, ``measured``, ``modelled`` and ``residual``.
    """
    return _axo.fit_motor_joint(joint, [str(p) for p in fit_logs],
                                [str(p) for p in validate_logs], method, one_stage, check_joint,
                                screen, str(config), progress)


def fit_motor_arm(shoulder_pack: str, elbow_pack: str, fit_pairs: Sequence[str],
                  validate_pairs: Sequence[str] = (), angle_unit: str = "detect",
                  check_pairs: bool = True, config: str = "",
                  progress: ProgressCallback = None) -> Dict[str, Any]:
    """Refits the whole arm from two joint-motor packs, as ``axo-fit-motor arm`` does.

    Pairs are ``"SHOULDER_LOG:ELBOW_LOG"``. Returns the same shape as :func:`fit_motor_joint`.
    """
    return _axo.fit_motor_arm(str(shoulder_pack), str(elbow_pack), list(fit_pairs),
                              list(validate_pairs), angle_unit, check_pairs, str(config), progress)


def calibrate_muscles(session: str, model: str = "2-muscle", method: str = "cmaes-lm",
                      seed: int = 1, starts: int = 0, evaluations: int = 0, particles: int = 0,
                      generations: int = 0, polish_iterations: int = 0, threads: int = 0,
                      emg_mode: str = "causal", config: str = "", out: str = "",
                      checkpoint: str = "", restart: bool = False, prior: Sequence[str] = (),
                      accept_poor: bool = False, progress: ProgressCallback = None) -> Dict[str, Any]:
    """Calibrates a wearer's Hill muscle parameters, as ``axo-fit-muscle`` does.

    ``method`` is one of the command's ``--optimizer`` names (cmaes-lm, pso-lm, pso, nlopt, ...).
    0 for ``starts``, ``evaluations``, ``particles``, ``generations``, ``polish_iterations`` or
    ``threads`` means the method's default (threads: all cores; the result does not depend on
    it). With ``out`` the pack is also written there (and a
    checkpoint beside it, so an interrupted call resumes); without, nothing is left on disk.
    ``prior`` is the command's ``--prior``: earlier wearers' muscle packs of the same model, whose
    mean and spread the CMA-ES starts from (cmaes-lm only; recorded in the pack).
    The pack's ``quality`` says whether it is poor (docs/reference/formats.md#pack-quality); a
    poor pack is written to ``out`` only with ``accept_poor`` (the command's ``--accept-poor``),
    else ValueError names why (the finished calibration stays in the checkpoint). Returned
    without ``out``, it is always returned, marked.
    Returns ``{"pack": dict, "lines": [...], "records": [...]}``, the records being every exercise
    re-simulated with the pack.
    """
    return _axo.calibrate_muscles(str(session), model, method, seed, starts, evaluations,
                                  particles, generations, polish_iterations, threads, emg_mode,
                                  str(config), str(out), str(checkpoint), restart,
                                  [str(p) for p in prior], accept_poor, progress)


def validate(packs: Sequence[str], motor_logs: Sequence[str] = (), arm_pairs: Sequence[str] = (),
             sessions: Sequence[str] = (), all_exercises: bool = False,
             progress: ProgressCallback = None) -> List[Dict[str, Any]]:
    """Scores packs on held-out data, as ``axo-validate`` does (without writing a report).

    Returns one dict per pack: ``kind``, ``requirement``, ``pooled_nmse``, ``pooled_rms``,
    ``passes`` and ``records`` (each with its figures and series, as in :func:`fit_motor_joint`).
    """
    return _axo.validate([str(p) for p in packs], [str(p) for p in motor_logs], list(arm_pairs),
                         [str(p) for p in sessions], all_exercises, progress)


def load_pack(path: str) -> Dict[str, Any]:
    """Reads a pack, refusing one whose format, version, kind or checksum is wrong (PackError or
    InputError naming the field)."""
    return _axo.load_pack(str(path))


def seal_pack(pack: Dict[str, Any]) -> Dict[str, Any]:
    """The pack with its checksum recomputed, for a pack edited in Python before it is given to
    the models or the runtime (which refuse a pack whose checksum does not match). A signature it
    carried is dropped: it signed other content."""
    return _axo.seal_pack(pack)


def verify_pack(path: str, trusted_key: str = "") -> Dict[str, Any]:
    """Checks a pack's checksum (raising when it does not match) and its signature: returns
    ``{"path", "kind", "checksum", "checksum_ok", "signature"}`` where ``signature`` is one of
    "unsigned", "malformed signature", "signature does not verify", "signed by another
    key" or "valid signature" (against ``trusted_key``, an axo-key
    public key file, when given)."""
    return _axo.verify_pack(str(path), str(trusted_key))
