"""The commands' console output and their --json: on the bundled dataset, every
command's --json parses and holds every figure its console text printed (each printed number is
some JSON number, to the precision printed, in the printed unit: s or ms, rad or deg, a fraction
or %), and every parameter line carries its unit (the unit of formats.md's table for that name).
"""
import json
import math
import os
import pathlib
import re
import subprocess

import pytest

from conftest import DATA, SOURCE

APPS = pathlib.Path(os.environ.get("AXO_APPS_DIR", SOURCE / "build" / "apps"))
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w])")
# Printed numbers that are not results: chapter numbers, dates and times, versions, file names.
NOT_FIGURES = [re.compile(p) for p in (
    r"ch\. \d+", r"\d{4}-\d\d-\d\dT[\d:]+Z", r"[\w./-]+\.(log|json|csv|txt|html)(@[\d.:]+)?",
    r"sha256:\w+", r"\d+/\d+", r"\(\d+(?:\.\d+)? %\)", r"requirement 50 %", r"exit code \d",
    r"channel \d")]
FACTORS = (1.0, 1e3, 1e-3, 180 / math.pi, 100.0)


def run(args, **kw):
    p = subprocess.run([str(APPS / args[0])] + [str(a) for a in args[1:]],
                       capture_output=True, text=True, **kw)
    assert p.returncode in (0, 3), p.stderr
    return p.stdout


def json_numbers(j, out):
    """Every number of a JSON document, and those written into a finding's `reason` text."""
    if isinstance(j, bool):
        return out
    if isinstance(j, (int, float)):
        out.append(float(j))
    elif isinstance(j, dict):
        for k, v in j.items():
            if k == "reason" and isinstance(v, str):
                out.extend(float(t) for t in NUMBER.findall(v))
            else:
                json_numbers(v, out)
    elif isinstance(j, list):
        for v in j:
            json_numbers(v, out)
    return out


def tolerance(token):
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (int(exponent or 0) - decimals) * 1.000001


def unmatched_figures(text, document):
    numbers = json_numbers(document, [])
    for pattern in NOT_FIGURES:
        text = pattern.sub(" ", text)
    missing = []
    for token in NUMBER.findall(text):
        value, tol = float(token), tolerance(token)
        if not any(abs(f * n - value) <= tol * max(1.0, 1e-12 * abs(value)) or
                   abs(-f * n - value) <= tol for n in numbers for f in FACTORS):
            missing.append(token)
    return missing


def both(args):
    text = run(args)
    document = json.loads(run(args + ["--json"]))
    return text, document


def elbow(name):
    return DATA / "elbow" / f"motor1_{name}.log"


@pytest.fixture(scope="module")
def fit_motor(tmp_path_factory):
    out = tmp_path_factory.mktemp("fit") / "elbow.pack.json"
    return both(["axo-fit-motor", "joint", "--joint", "elbow", "--fit", elbow("rs_60_0.1"),
                 elbow("sw_60_0.2"), "--validate", elbow("rs_60_0.15"), "--out", out]), out


def test_fit_motor_json_holds_every_printed_figure(fit_motor):
    (text, document), out = fit_motor
    assert document["pack_file"] == str(out) and document["pack"]["kind"] == "joint-motor"
    assert json.loads(out.read_text()) == document["pack"]
    assert unmatched_figures(text, document) == []


def units_from_formats_md():
    table = {}
    rows = re.findall(r"^\| `(\w+)` \| ([^|]*) \|", (SOURCE / "docs/reference/formats.md")
                      .read_text(), re.M)
    for name, unit in rows:
        table.setdefault(name, unit.strip().replace("²", "^2"))
    return table


def test_every_printed_parameter_has_its_unit(fit_motor):
    (text, _), _ = fit_motor
    units = units_from_formats_md()
    line = re.compile(r"^  (\w+)\s+([-+]?\d[\d.]*(?:e[-+]?\d+)?)\s+(.*)$")
    seen = 0
    for row in text.splitlines():
        m = line.match(row)
        if not m or m.group(1) in ("pooled",):
            continue
        name, rest = m.group(1), m.group(3)
        assert not rest.startswith(("+-", "AT ", "not ")), f"no unit: {row}"
        if name in units and units[name] not in ("", "–"):
            assert rest.startswith(units[name] + " "), f"{row}: expected {units[name]}"
            seen += 1
        elif name == "current_monitor_time_constant":
            assert rest.startswith("s "), row
            seen += 1
    assert seen >= 9  # beta, gamma, sigma, k_t, k_f, then the one-stage k_t, b, tau_c, sigma


def test_validate_json_is_the_report_and_holds_every_printed_figure(fit_motor, tmp_path):
    _, pack = fit_motor
    args = ["axo-validate", "--pack", pack, "--motor-log", elbow("sw_60_0.25"), elbow("rs_60_0.3"),
            "--out", tmp_path / "report"]
    text, document = both(args)
    # The document is the report.json the same run wrote, plus where it went.
    report = json.loads((tmp_path / "report" / "report.json").read_text())
    assert document.pop("report_dir") == str(tmp_path / "report")
    assert document == report
    assert unmatched_figures(text.split("report:")[0], document) == []


def test_inspect_json_holds_every_printed_figure():
    files = [elbow("rs_60_0.1"), DATA / "elbow" / "input_rs_60_0.1.log",
             DATA / "wearer" / "flexion-1_kincom.txt", DATA / "wearer" / "flexion-1_emg0.csv",
             DATA / "wearer" / "flexion-1_imu0.csv", DATA / "wearer" / "session.json",
             DATA / "truth.pack.json"]
    text, document = both(["axo-inspect"] + files)
    assert [d["file"] for d in document] == [str(f) for f in files]
    for line, d in zip(text.splitlines(), document):
        assert d["summary"] == line
        assert unmatched_figures(line, d["figures"]) == [], line
    # No figure carries more digits than it means (no "43.9991979598999 s").
    assert not re.search(r"\d\.\d{7,}", text), text


def test_screening_json_holds_the_zeros(fit_motor):
    text, document = both(["axo-inspect", "--joint", "elbow", elbow("rs_60_0.3")])
    assert "screening" in document[0]
    assert unmatched_figures(text, document) == []


def test_fit_muscle_json_holds_every_printed_figure(tmp_path):
    args = ["axo-fit-muscle", "--session", DATA / "wearer" / "session.json", "--quiet", "--out",
            tmp_path / "m.pack.json", "--seed", "2", "--accept-poor"]
    text = run(args)
    document = json.loads(run(args + ["--json"]))
    assert document["pack"]["kind"] == "muscle"
    assert unmatched_figures(text, document) == []
    assert not re.search(r"\d\.\d{7,}", text), text


def test_pack_inspect_json(tmp_path):
    text, document = both(["axo-pack", "inspect", DATA / "truth.pack.json"])
    assert document["kind"] == "arm" and document["checksum_ok"] is True
    assert document["signature"] == "unsigned" and "unsigned" in text


def test_controller_sim_json_is_its_report_and_holds_every_printed_figure(tmp_path):
    args = ["axo-controller-sim", "--arm", DATA / "truth.pack.json", "--scenario", "trajectory",
            "--out", tmp_path / "cs"]
    text, document = both(args)
    assert document.pop("report_dir") == str(tmp_path / "cs")
    assert document == json.loads((tmp_path / "cs" / "report.json").read_text())
    assert unmatched_figures(text.split("report:")[0], document) == []


def test_arm_json_holds_the_run_summary_it_prints(tmp_path):
    # One run: the summary on stderr and the document on stdout describe the same run.
    p = subprocess.run([str(APPS / "axo-arm"), "--arm", str(DATA / "truth.pack.json"), "--link",
                        "sim", "--hold", "--duration", "0.5", "--sim-unpaced", "--log",
                        str(tmp_path / "log"), "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    document = json.loads(p.stdout)
    assert document["stopped"] == "finished" and document["ticks"] > 90
    summary = "\n".join(l for l in p.stderr.splitlines() if not l.startswith("axo-arm: link:"))
    assert unmatched_figures(summary, document) == []


def test_pack_verify_json(tmp_path):
    key = tmp_path / "lab.key"
    run(["axo-pack", "keygen", "--out", key])
    signed = tmp_path / "signed.pack.json"
    run(["axo-pack", "sign", "--key", key, DATA / "truth.pack.json", "--out", signed])
    text, document = both(["axo-pack", "verify", "--public-key", f"{key}.pub", signed])
    assert document["signature"] == "valid signature" and document["checksum_ok"] is True
    assert document["public_key"].startswith(text.split("valid signature by ")[1][:16])


def test_the_arm_refit_prints_every_parameter_with_its_unit_and_json_holds_them(fit_motor,
                                                                                tmp_path):
    _, elbow_pack = fit_motor
    shoulder = tmp_path / "shoulder.pack.json"
    s = DATA / "shoulder"
    run(["axo-fit-motor", "joint", "--joint", "shoulder", "--fit", s / "motor1_rs_60_0.1.log",
         s / "motor1_sw_60_0.3.log", "--out", shoulder])
    b = DATA / "both"
    text, document = both(["axo-fit-motor", "arm", "--shoulder", shoulder, "--elbow", elbow_pack,
                           "--fit", f"{b}/motor2_both_square.log:{b}/motor1_both_square.log",
                           "--validate", f"{b}/motor2_both_sine_2.log:{b}/motor1_both_sine_2.log",
                           "--out", tmp_path / "arm.pack.json"])
    assert document["command"] == "arm" and document["pack"]["kind"] == "arm"
    line = re.compile(r"^  ([\w.]+)\s+([-+]?\d[\d.]*(?:e[-+]?\d+)?)\s+(\S+(?: \S+)*?)\s+\+- ")
    params = [line.match(r) for r in text.splitlines()]
    params = [m for m in params if m]
    assert len(params) == 9  # the mass scale and four ratios per joint
    for m in params:
        assert m.group(3) and not m.group(3).startswith("+-"), m.group(0)
    assert unmatched_figures(text, document) == []
