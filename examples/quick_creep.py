#!/usr/bin/env python3
"""Run the quick creep study from Python, plot its creep curve and print E and sigma_peak.

    PYTHONPATH=build/python python3 examples/quick_creep.py [--out out/quick-py] [--ucs]

The creep test goes to OUT (results.h5, results.xdmf, report/report.md with figures); Ctrl-C stops it
with the checkpoint kept and `--resume` continues. E is from the first loading ramp of the
creep test; --ucs also runs the UCS test of the same specimen for sigma_peak at failure (the
quick study's stages stop at 9.9 MPa, well below it). Plotting needs python3-matplotlib and
is skipped without it.
"""
import argparse
import pathlib
import sys

import creepdem

here = pathlib.Path(__file__).resolve().parent
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--study", default=str(here.parent / "studies" / "quick.toml"))
ap.add_argument("--out", default="out/quick-py")
ap.add_argument("--resume", action="store_true")
ap.add_argument("--ucs", action="store_true", help="also run the UCS test (sigma_peak at failure)")
args = ap.parse_args()

study = creepdem.load_study(args.study)


def progress(p):
    print(f"\r[stage {p['stage']} {p['phase']:<8}] sigma1 {p['sigma1'] / 1e6:7.3f} MPa  eps1 {p['eps1']:.3e}  "
          f"{100 * p['fraction']:3.0f} %", end="", file=sys.stderr, flush=True)


r = creepdem.run(study, args.out, resume=args.resume, progress=progress)
print(file=sys.stderr)
print(f"results in {r.out_dir}")
print(f"E (creep test, first ramp) = {r.youngs_modulus / 1e9:.2f} GPa")
print(f"sigma_peak of the creep test = {r.peak_stress / 1e6:.2f} MPa"
      f" ({'failed: ' + r.failure['description'] if r.failure['failed'] else 'no failure'})")
if args.ucs:
    u = creepdem.ucs(study)
    print(f"UCS test: E = {u['youngs_modulus'] / 1e9:.2f} GPa, sigma_peak = {u['peak_stress'] / 1e6:.2f} MPa")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed (Debian: python3-matplotlib): no plot")
    sys.exit(0)

s = r.series
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(s["t_lab"] / 3600, s["eps1"] * 100, color="tab:blue")
ax.set_xlabel("lab time [h]")
ax.set_ylabel("axial strain eps1 [%]", color="tab:blue")
ax2 = ax.twinx()
ax2.plot(s["t_lab"] / 3600, s["sigma1"] / 1e6, color="tab:red", lw=0.8)
ax2.set_ylabel("sigma1 [MPa]", color="tab:red")
ax.set_title(f"{study.name}: creep curve")
fig.tight_layout()
png = pathlib.Path(r.out_dir) / "creep_curve_py.png"
fig.savefig(png, dpi=120)
print(f"plot: {png}")
