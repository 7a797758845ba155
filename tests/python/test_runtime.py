"""The runtime's controller and estimator from Python, the code axo-arm runs, against the golden
vectors (skipped without ../shared)."""
import json

import numpy as np
import pytest

import axo


def test_computed_torque_on_the_reference_gives_the_models_current(vectors, data):
    # On its reference (theta, dtheta and ddtheta of a golden state, no error yet), the
    # computed-torque law commands the current whose dynamics give that acceleration:
    # ddtheta = B^-1 (N k_t i - n) (arm_states.json), at the section-9 values the bundled truth
    # pack carries.
    states = json.loads((vectors / "arm_states.json").read_text())["states"]
    pack = axo.load_pack(data / "truth.pack.json")
    checked = 0
    for s in states:
        c = axo.ComputedTorqueController(pack)
        out = c.tick(s["theta"], s["dtheta"], s["theta"], s["dtheta"], s["ddtheta"])
        if any(out["saturated"]):
            continue  # the current limit, not the model, decides there
        assert out["fault"] == "none" and all(out["driver_enabled"])
        np.testing.assert_allclose(out["current_A"], s["current"], rtol=1e-9, atol=1e-12)
        checked += 1
    assert checked >= 5


def test_the_controller_refuses_a_bad_pack_and_a_bad_mode(data):
    pack = axo.load_pack(data / "truth.pack.json")
    c = axo.ComputedTorqueController(pack)
    with pytest.raises(ValueError, match="mode"):
        c.tick([0, 0], [0, 0], [0, 0], mode="fast")
    out = c.tick([float("nan"), 0], [0, 0], [0, 0])
    assert out["fault"] == "non_finite_sensor" and out["current_A"] == [0.0, 0.0]
    with pytest.raises(axo.PackError):
        axo.ComputedTorqueController(axo.load_pack(data / "wearer" / "truth.pack.json"))


def test_the_estimators_envelope_on_the_grid_matches_the_causal_vector(vectors, data):
    fs = json.loads((vectors / "emg_chain_params.json").read_text())["fs_used_hz"]
    stream = np.genfromtxt(vectors / "emg_chain_stream.csv", delimiter=",", names=True)
    grid = np.genfromtxt(vectors / "emg_chain_grid.csv", delimiter=",", names=True)
    params = json.loads((vectors / "muscle2_params.json").read_text())
    triceps = [dict(m, channel={"band": 0, "pod": 1}) for m in params["muscles"]
               if m["name"] == "triceps"]
    pack = axo.load_pack(data / "wearer" / "truth.pack.json")
    pack["parameters"].update({"model": "triceps", "emg_rate_hz": fs, "muscles": triceps})
    est = axo.TorqueEstimator(axo.seal_pack(pack))
    scale = np.abs(grid["psi_causal"]).max()
    k = 0
    for t, expected in zip(grid["grid_rel_s"], grid["psi_causal"]):
        while k < len(stream) and stream["t_rel_s"][k] <= t:
            est.push_emg(0, stream["t_rel_s"][k], [int(stream["emg"][k])] + [0] * 7)
            k += 1
        est.grid_step(t, 90.0, 0.0)
        assert est.psi(0) == pytest.approx(expected, abs=1e-9 * scale)
