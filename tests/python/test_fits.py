"""axo fits, validation and packs through the Python API: parameter recovery on the bundled
dataset (simulated with known parameters, datasets/synthetic/truth.pack.json), the records'
series, Ctrl-C, and refused packs."""
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import axo
from conftest import truth_joint

ELBOW_FIT = ["rs_60_0.1", "rs_60_0.2", "rs_60_0.3", "sw_60_0.2", "sw_60_0.3"]
ELBOW_VALIDATE = ["rs_60_0.15", "sw_60_0.25"]


def elbow_logs(data, names):
    return [str(data / "elbow" / f"motor1_{n}.log") for n in names]


@pytest.fixture(scope="module")
def elbow_fit():
    from conftest import DATA
    lines = []
    r = axo.fit_motor_joint("elbow", elbow_logs(DATA, ELBOW_FIT), elbow_logs(DATA, ELBOW_VALIDATE),
                            progress=lines.append)
    return r, lines


def test_the_elbow_fit_recovers_the_identifiable_ratios(elbow_fit):
    # k_t/J, b/J, tau_c/J and sigma (the identifiable combinations) within the 5 % the motor-fit
    # recovery allows (tests/ident/motor/motor_fit_test.cpp holds the tighter, error-scaled bound).
    r, lines = elbow_fit
    got, truth = r["pack"]["parameters"], truth_joint("elbow")
    for num in ("k_t", "viscous_motor_side", "coulomb_motor_side"):
        assert got[num] / got["inertia_motor_side"] == pytest.approx(
            truth[num] / truth["inertia_motor_side"], rel=0.05), num
    assert got["sigma"] == pytest.approx(truth["sigma"], rel=0.05)
    assert r["pack"]["kind"] == "joint-motor"
    assert "k_t" in r["summary"]
    assert lines and lines[0].kind == "message" and str(lines[0]).startswith("fitting the elbow")


def test_the_fit_records_carry_measured_modelled_and_residual(elbow_fit):
    r, _ = elbow_fit
    # The screening may cut a log into the spans it keeps: at least one record per log.
    assert len(r["records"]) >= len(ELBOW_FIT)
    assert {rec["name"].split("@")[0] for rec in r["records"]} <= {
        f"motor1_{n}.log" for n in ELBOW_FIT}
    for rec in r["records"]:
        assert rec["unit"] == "rad/s"
        np.testing.assert_array_equal(rec["residual"], rec["measured"] - rec["modelled"])
        # NMSE = 1 - ||y - y^||^2 / ||y - mean y||^2 (docs/reference/model.md#fit-metric).
        y, e = rec["measured"], rec["residual"]
        assert rec["nmse"] == pytest.approx(1 - np.sum(e**2) / np.sum((y - y.mean())**2), abs=1e-9)
        assert rec["nmse"] > 0.99


def test_validate_scores_the_fitted_pack_on_held_out_logs(elbow_fit, data, tmp_path):
    r, _ = elbow_fit
    pack = tmp_path / "elbow.pack.json"
    pack.write_text(json.dumps(r["pack"]))
    [v] = axo.validate([pack], motor_logs=elbow_logs(data, ELBOW_VALIDATE))
    assert v["kind"] == "joint-motor" and v["requirement"] == 0.8
    assert v["passes"] and v["pooled_nmse"] > 0.999
    assert len(v["records"]) == 2
    # The pack read back is the pack written (the checksum holds), and unsigned.
    assert axo.load_pack(pack) == r["pack"]
    assert axo.verify_pack(pack)["signature"] == "unsigned"


def test_an_edited_pack_is_refused(elbow_fit, tmp_path):
    r, _ = elbow_fit
    edited = dict(r["pack"])
    edited["parameters"] = dict(edited["parameters"], k_t=1.0)
    path = tmp_path / "edited.pack.json"
    path.write_text(json.dumps(edited))
    with pytest.raises((axo.PackError, axo.InputError), match="checksum"):
        axo.load_pack(path)


def test_a_bad_log_is_an_input_error_naming_the_file(data, tmp_path):
    bad = tmp_path / "motor1_bad.log"
    bad.write_text("time,angle,velocity,current\n300,1,2\n")
    with pytest.raises(axo.InputError) as err:
        axo.fit_motor_joint("elbow", [str(bad)])
    assert err.value.file == str(bad) and err.value.line == 2


def test_bad_arguments_are_value_errors(data):
    with pytest.raises(ValueError, match="method"):
        axo.fit_motor_joint("elbow", elbow_logs(data, ELBOW_FIT), method="three-stage")
    with pytest.raises(ValueError, match="emg_mode"):
        axo.calibrate_muscles(str(data / "wearer" / "session.json"), emg_mode="other")


def test_the_arm_refit_finds_the_links_as_simulated(elbow_fit, data, tmp_path):
    # The bundled two-joint logs were simulated with the configured links: the MAP refit's mass
    # scale of the links comes back at 1 within 1 % (tests/ident/motor/motor_fit_test.cpp, ArmRecovery), and
    # the refitted arm explains the held-out pairs.
    shoulder = axo.fit_motor_joint(
        "shoulder", [str(data / "shoulder" / f"motor1_{n}.log")
                     for n in ("rs_60_0.1", "rs_60_0.3", "rs_60_0.5", "sw_60_0.3", "sw_60_0.5")])
    packs = {}
    for joint, r in (("shoulder", shoulder), ("elbow", elbow_fit[0])):
        packs[joint] = tmp_path / f"{joint}.pack.json"
        packs[joint].write_text(json.dumps(r["pack"]))

    def pair(t):
        return f"{data}/both/motor2_{t}.log:{data}/both/motor1_{t}.log"

    arm = axo.fit_motor_arm(packs["shoulder"], packs["elbow"],
                            [pair("both_square"), pair("both_sine")],
                            [pair("both_square_2"), pair("both_sine_2")])
    pack = arm["pack"]
    assert pack["kind"] == "arm" and pack["at_bound"] == []
    truth = json.loads((data / "truth.pack.json").read_text())["parameters"]["links"]
    mu = pack["parameters"]["links"][0]["m"] / truth[0]["m"]
    assert mu == pytest.approx(1.0, abs=0.01)
    assert pack["validation"]["nmse"] > 0.999
    assert len(arm["records"]) == 4  # two pairs, two joints each
    for rec in arm["records"]:
        np.testing.assert_array_equal(rec["residual"], rec["measured"] - rec["modelled"])


def test_calibrate_muscles_gives_the_commands_pack(data, tmp_path):
    # The same calibration through the command line (an independent path to the same core): the
    # same parameters for the same seed, and the pooled validation above the thesis's 0.75.
    import subprocess
    session = str(data / "wearer" / "session.json")
    lines = []
    r = axo.calibrate_muscles(session, seed=3, progress=lines.append)
    messages = [str(p) for p in lines if p.kind == "message"]
    assert r["pack"]["kind"] == "muscle" and r["lines"] == messages
    assert not any("axo-calibration-" in m for m in messages), messages  # no temporary file
    out = tmp_path / "cli.pack.json"
    # The pack is poor (formats.md#pack-quality): the command writes it only when asked; the call
    # returns it marked.
    assert r["pack"]["quality"]["poor"] is True
    subprocess.run([os.environ["AXO_FIT_MUSCLE"], "--session", session, "--seed", "3", "--quiet",
                    "--accept-poor", "--out", str(out)], check=True, capture_output=True)
    assert json.loads(out.read_text())["parameters"] == r["pack"]["parameters"]
    assert len(r["records"]) == 4
    for rec in r["records"]:
        np.testing.assert_array_equal(rec["residual"], rec["measured"] - rec["modelled"])
    [v] = axo.validate([out], sessions=[session])
    assert v["kind"] == "muscle" and v["pooled_nmse"] > 0.75


def test_a_calibrations_progress_reaches_python_at_least_once_a_second(data):
    # The command line's progress line as figures, at its rate: during the search (the CMA-ES)
    # the callback is called at least once a second (the command's terminal line is redrawn
    # twice a second), with the phase, done of the budget, the best objective, the rate, elapsed
    # and remaining. The polish reports per Levenberg-Marquardt iteration, as the command does.
    events = []
    t0 = time.monotonic()
    axo.calibrate_muscles(str(data / "wearer" / "session.json"), seed=2, evaluations=40000,
                          progress=lambda p: events.append((time.monotonic() - t0, p)))
    meter = [(t, p) for t, p in events if p.kind == "progress"]
    search = [t for t, p in meter if "CMA-ES" in p.phase]
    assert len(search) >= 3, [str(p) for _, p in events]
    gaps = [b - a for a, b in zip(search, search[1:])]
    every = [t for t, _ in meter]
    print(f"{len(search)} progress events in the {search[-1] - search[0]:.1f} s search, longest "
          f"gap {max(gaps):.2f} s; {len(meter)} in all, longest gap "
          f"{max(b - a for a, b in zip(every, every[1:])):.2f} s")
    assert max(gaps) <= 1.0
    assert any("LM polish" in p.phase for _, p in meter)
    for _, p in meter:
        assert p.phase.startswith("start 1/1") and p.units and p.budget > 0
        assert 0 <= p.done <= p.budget * 1.001 and p.elapsed_s >= 0 and p.rate_per_s >= 0
        assert p.best_objective is None or p.best_objective > 0
        assert str(p) == p.text and p.phase in p.text
    assert any(p.best_objective is not None and p.remaining_s is not None for _, p in meter)


def test_the_calibrations_settings_reach_the_optimizer(data):
    # The command's --starts, --particles, --generations given as arguments: the pack's
    # `optimizer` block records what ran.
    r = axo.calibrate_muscles(str(data / "wearer" / "session.json"), method="pso", starts=1,
                              particles=5, generations=3, threads=1)
    o = r["pack"]["optimizer"]
    assert (o["name"], o["starts"], o["particles"], o["generations"]) == ("pso", 1, 5, 3)
    with pytest.raises(ValueError, match="negative"):
        axo.calibrate_muscles(str(data / "wearer" / "session.json"), particles=-1)


def test_a_prior_reaches_the_cmaes_and_is_refused_elsewhere(data, tmp_path):
    # The command's --prior as an argument: the CMA-ES's start is the earlier pack's values (one
    # pack: the mean is that pack), recorded in the optimizer block; the prior pack is a hashed
    # input; a method without a CMA-ES refuses it.
    session = str(data / "wearer" / "session.json")
    first = tmp_path / "first.pack.json"
    axo.calibrate_muscles(session, evaluations=200, polish_iterations=5, out=str(first),
                          accept_poor=True)
    r = axo.calibrate_muscles(session, evaluations=200, polish_iterations=5, seed=5,
                              prior=[first])
    start = r["pack"]["optimizer"]["cmaes_start"]
    biceps = json.loads(first.read_text())["parameters"]["muscles"][0]
    assert start["mean"][7] == biceps["F_CEmax"]
    assert str(first) in [i["path"] for i in r["pack"]["inputs"]]
    with pytest.raises(ValueError, match="only cmaes-lm"):
        axo.calibrate_muscles(session, method="pso", starts=1, prior=[str(first)])


def test_ctrl_c_stops_a_calibration_with_keyboard_interrupt(data):
    # SIGINT half a second into a calibration that would run for minutes (PSO, 200 starts): the
    # call raises KeyboardInterrupt soon after; the latency is printed, not asserted (speed is for
    # benchmarks), and the flag is cleared so the next call runs.
    session = str(data / "wearer" / "session.json")
    sent = []

    def interrupt():
        time.sleep(0.5)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        axo.calibrate_muscles(session, method="pso", threads=1)
    print(f"KeyboardInterrupt {time.monotonic() - sent[0]:.3f} s after SIGINT")
    r = axo.fit_motor_joint("elbow", [str(data / "elbow" / "motor1_rs_60_0.1.log")],
                            check_joint=False)
    assert r["pack"]["kind"] == "joint-motor"
