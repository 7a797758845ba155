"""axo readers: the records against the files read independently with numpy, in SI units, and
bad input raised as axo.InputError naming file and line."""
import numpy as np
import pytest

import axo


def test_motor_log_is_in_si_units_and_views_the_file(data):
    path = data / "elbow" / "motor1_rs_60_0.1.log"
    log = axo.read_motor_log(path)
    raw = np.genfromtxt(path, delimiter=",", names=True)
    assert log.angle_unit == "degrees" and log.angle_unit_detected
    np.testing.assert_allclose(log.time_s, raw["time"] / 1000.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(log.angle_joint_rad, np.radians(raw["angle"]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(log.current_A, raw["current"], rtol=0, atol=1e-12)
    assert log.line[0] == 2 and len(log.line) == len(raw)
    assert log.time_s.dtype == np.float64 and log.time_s.flags["C_CONTIGUOUS"]


def test_every_format_of_the_bundled_dataset(data):
    manifest = axo.read_session_manifest(data / "wearer" / "session.json")
    assert len(manifest.exercises) == 4 and set(manifest.bands) == {0, 1}
    ex = manifest.exercises[0]
    kincom = axo.read_kincom_export(ex.kincom_path)
    assert kincom.exercise in ("flexion", "extension")
    # The Kin-Com's torque is the force times the lever arm (signed by the exercise).
    np.testing.assert_allclose(np.abs(kincom.torque_Nm), np.abs(kincom.force_N) * kincom.lever_arm_m,
                               rtol=1e-12)
    emg = axo.read_myo_emg(ex.emg_path[0])
    assert emg.pods.shape == (len(emg.time_s), 8)
    assert emg.pods.min() >= -128 and emg.pods.max() <= 127
    imu = axo.read_myo_imu(ex.imu_path[0])
    assert imu.accel_m_s2.shape == (len(imu.time_s), 3)
    # At rest the accelerometer reads about one g.
    assert 0.5 * 9.81 < np.linalg.norm(imu.accel_m_s2, axis=1).mean() < 1.5 * 9.81
    inp = axo.read_input_log(data / "elbow" / "input_rs_60_0.1.log")
    assert inp.pwm.shape[1] == 2 and inp.pwm.max() <= 255


def test_a_bad_row_names_file_and_line(tmp_path, data):
    good = (data / "elbow" / "motor1_rs_60_0.1.log").read_text().splitlines()
    good[5] = "not,a,number,row"
    bad = tmp_path / "bad.log"
    bad.write_text("\n".join(good) + "\n")
    with pytest.raises(axo.InputError) as err:
        axo.read_motor_log(bad)
    assert err.value.file == str(bad)
    assert err.value.line == 6
    assert err.value.problem
    assert isinstance(err.value, ValueError)


def test_a_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(axo.InputError) as err:
        axo.read_kincom_export(tmp_path / "absent.txt")
    assert err.value.file.endswith("absent.txt")
    assert err.value.line == 0  # the file as a whole, not a line of it
