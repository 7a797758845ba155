#!/usr/bin/env python3
"""A notebook-style walk through the axo Python module on the bundled dataset.

1. Fit the bundled elbow's friction and motor constants (what `axo-fit-motor joint` does).
2. Plot measured against modelled motor velocity for one fit log, with a zoom on 3 s.
3. Calibrate the bundled wearer's 2-muscle model (what `axo-fit-muscle` does) and plot one
   exercise's torque.

Run from anywhere after the build: PYTHONPATH=build/python python3 examples/fit_and_calibrate.py
(cells are separated by `# %%`, so editors that know them run it cell by cell).
"""
# %%
import argparse
import pathlib

import matplotlib
import matplotlib.pyplot as plt

import axo

root = pathlib.Path(__file__).resolve().parents[1]
data = root / "datasets" / "synthetic"
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default=str(root / "reports" / "examples"),
                    help="folder for the plots (PNG)")
out = pathlib.Path(parser.parse_args().out)
out.mkdir(parents=True, exist_ok=True)
print(f"axo {axo.__version__} ({axo.git_revision}), matplotlib backend {matplotlib.get_backend()}")

# %% 1. The elbow: five fit logs, two held out.
elbow = data / "elbow"
fit = [elbow / f"motor1_{n}.log" for n in ("rs_60_0.1", "rs_60_0.2", "rs_60_0.3", "sw_60_0.2",
                                          "sw_60_0.3")]
held_out = [elbow / f"motor1_{n}.log" for n in ("rs_60_0.15", "sw_60_0.25")]
result = axo.fit_motor_joint("elbow", [str(p) for p in fit], [str(p) for p in held_out],
                             progress=print)
p = result["pack"]["parameters"]
print(f"k_t = {p['k_t']:.4f} N m/A, b = {p['viscous_motor_side']:.3e} N m s/rad, "
      f"tau_c = {p['coulomb_motor_side']:.4f} N m, sigma = {p['sigma']:.4f} s/rad")

# %% 2. Measured against modelled velocity: measured as points on top, modelled as a line.
rec = result["records"][0]
fig, (full, zoom) = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": [3, 1]})
for ax in (full, zoom):
    ax.plot(rec["time_s"], rec["modelled"], "-", color="tab:orange", lw=1.2, label="modelled")
    ax.plot(rec["time_s"], rec["measured"], ".", color="tab:blue", ms=2, label="measured",
            zorder=3)
    ax.set_xlabel("time [s]")
t0 = rec["time_s"][0] + 10.0
zoom.set_xlim(t0, t0 + 3.0)
full.set_xlim(rec["time_s"][0], rec["time_s"][-1])
full.set_ylabel(f"motor velocity [{rec['unit']}]")
full.set_title(f"{rec['name']}: NMSE {rec['nmse']:.4f}")
zoom.set_title("3 s zoom")
full.legend(loc="upper right")
fig.tight_layout()
fig.savefig(out / "elbow_velocity.png", dpi=100)
print(f"wrote {out / 'elbow_velocity.png'}")

# %% 3. The bundled wearer, 2-muscle model.
cal = axo.calibrate_muscles(str(data / "wearer" / "session.json"), model="2-muscle", seed=1,
                            progress=print)
for r in cal["records"]:
    print(f"{r['name']:<24} NMSE {r['nmse']:.3f}  RMS {r['rms']:.2f} {r['unit']}")
ex = cal["records"][1]
fig, ax = plt.subplots(figsize=(8, 3.5))
ax.plot(ex["time_s"], ex["modelled"], "-", color="tab:orange", label="modelled (2-muscle)")
ax.plot(ex["time_s"], ex["measured"], ".", color="tab:blue", ms=2, label="Kin-Com", zorder=3)
ax.set_xlim(ex["time_s"][0], ex["time_s"][-1])
ax.set_xlabel("time [s]")
ax.set_ylabel(f"elbow torque [{ex['unit']}]")
ax.set_title(f"{ex['name']}: NMSE {ex['nmse']:.3f}")
ax.legend()
fig.tight_layout()
fig.savefig(out / "wearer_torque.png", dpi=100)
print(f"wrote {out / 'wearer_torque.png'}")
