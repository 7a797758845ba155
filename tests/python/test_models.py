"""axo models against the golden vectors of the independent reference implementation
(../shared/spec/vectors, skipped when absent) and closed forms, through the Python API."""
import json

import numpy as np
import pytest

import axo


def columns(path):
    return np.genfromtxt(path, delimiter=",", names=True)


@pytest.mark.parametrize("joint", ["shoulder", "elbow"])
def test_friction_current_matches_the_vectors(vectors, joint):
    v = json.loads((vectors / "friction_current.json").read_text())
    p = v[joint]
    got = axo.friction_current(np.array(v["omega"]), p["beta"], p["gamma"], p["sigma"])
    np.testing.assert_allclose(got, p["i_f"], rtol=0, atol=1e-12)


def test_friction_torque_is_the_current_scaled_by_k_f():
    w = np.linspace(-300, 300, 61)
    k_f = 0.0666
    np.testing.assert_allclose(axo.friction_torque(w, k_f * 7e-4, k_f * 0.54, 0.089),
                               k_f * axo.friction_current(w, 7e-4, 0.54, 0.089), rtol=1e-14)


@pytest.mark.parametrize("joint", ["shoulder", "elbow"])
def test_joint_simulation_matches_the_vectors(vectors, joint):
    p = json.loads((vectors / "joint_sim_params.json").read_text())["joints"][joint]
    c = columns(vectors / p["file"])
    params = {"joint": joint, "gear_ratio": 50.0, "inertia_motor_side": p["J"], "k_t": p["k_t"],
              "k_f": p["k_f"], "beta": p["beta"], "gamma": p["gamma"], "sigma": p["sigma"],
              "viscous_motor_side": p["k_f"] * p["beta"],
              "coulomb_motor_side": p["k_f"] * p["gamma"]}
    t = c["time_ms"] / 1000.0
    acc = axo.simulate_joint(params, t, c["current_A"], p["omega0"], 0.0, hold="zoh", rtol=1e-11,
                             atol=1e-11)
    np.testing.assert_allclose(acc["omega_motor_rad_s"], c["omega"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(acc["omega_filtered_rad_s"], c["omega_filtered_continuous"],
                               rtol=0, atol=1e-6)
    euler = axo.simulate_joint(params, t, c["current_A"], p["omega0"], 0.0, hold="zoh",
                               integrator="euler")
    np.testing.assert_allclose(euler["omega_motor_rad_s"], c["omega_euler"], rtol=0, atol=1e-9)


def test_emg_envelope_matches_the_vectors(vectors):
    fs = json.loads((vectors / "emg_chain_params.json").read_text())["fs_used_hz"]
    c = columns(vectors / "emg_chain_stream.csv")
    got = axo.emg_envelope(c["emg"], fs)
    scale = np.abs(c["envelope_over_128"]).max()
    np.testing.assert_allclose(got, c["envelope_over_128"], rtol=0, atol=1e-9 * scale)


def test_a_constant_current_settles_at_the_friction_balance(data):
    # Closed form: at steady state k_t i = b w + tau_c tanh(sigma w / 2); the simulator gets there.
    truth = json.loads((data / "truth.pack.json").read_text())["parameters"]["joints"]["elbow"]
    t = np.arange(0, 30.0, 0.01)  # J / b is about 1 s
    i = np.full_like(t, 0.8)
    w = axo.simulate_joint(truth, t, i)["omega_motor_rad_s"][-1]
    torque = axo.friction_torque(np.array([w]), truth["viscous_motor_side"],
                                 truth["coulomb_motor_side"], truth["sigma"])[0]
    assert torque == pytest.approx(truth["k_t"] * 0.8, rel=1e-6)


def test_muscle_torque_matches_the_vectors(vectors, data):
    # The vectors' triceps (the biceps's printed C1, C2 break the admissibility rule the runtime
    # enforces, so a pack cannot carry it) in a muscle pack, through the runtime's own loader.
    params = json.loads((vectors / "muscle2_params.json").read_text())
    pack = axo.load_pack(data / "wearer" / "truth.pack.json")
    triceps = [m for m in params["muscles"] if m["name"] == "triceps"]
    pack["parameters"].update({"model": "triceps", "geometry": "excursion", "muscles": triceps})
    with pytest.raises(axo.PackError, match="checksum"):
        axo.muscle_torque(pack, np.zeros((1, 1)), np.zeros(1), np.zeros(1))
    pack = axo.seal_pack(pack)
    inputs = columns(vectors / "muscle2_inputs.csv")
    out = columns(vectors / "muscle2_excursion.csv")
    tau = axo.muscle_torque(pack, inputs["psi_triceps"][:, None], inputs["theta_e_deg"],
                            inputs["theta_s_deg"])
    scale = np.abs(out["torque_triceps"]).max()
    np.testing.assert_allclose(tau, out["torque_triceps"], rtol=0, atol=1e-6 * scale)


def test_arm_simulation_matches_the_vectors(vectors, data):
    # The section-9 values (the bundled truth pack carries them), currents held over each 10 ms.
    c = columns(vectors / "arm_sim.csv")
    pack = axo.load_pack(data / "truth.pack.json")
    current = np.column_stack([c["i0_A"], c["i1_A"]])
    theta0 = (c["theta0"][0], c["theta1"][0])
    acc = axo.simulate_arm(pack, c["t_s"], current, theta0, hold="zoh", rtol=1e-11, atol=1e-12)
    eul = axo.simulate_arm(pack, c["t_s"], current, theta0, hold="zoh", integrator="euler")
    for j in (0, 1):
        np.testing.assert_allclose(acc["theta_rad"][:, j], c[f"theta{j}"], rtol=0, atol=1e-6)
        np.testing.assert_allclose(acc["dtheta_rad_s"][:, j], c[f"dtheta{j}"], rtol=0, atol=1e-6)
        np.testing.assert_allclose(eul["theta_rad"][:, j], c[f"euler_theta{j}"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(eul["dtheta_rad_s"][:, j], c[f"euler_dtheta{j}"], rtol=0,
                                   atol=1e-9)
