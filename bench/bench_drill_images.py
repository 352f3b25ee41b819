"""Accuracy of the image chain on synthetic micro-drill tips across noise and blur.

For every (noise, blur) level and seed: render the default drill (diameter 652 px like the
seeds' 0.3 mm drill at 0.4569 um/px, corner radii 8 and 9 px, uneven light 0.3), measure it
with ``measure_drill_image`` (geometric margin fit), and compare with the rendered truth.
Prints a markdown table (max |error| over the seeds; px) and the time per image.

With ``--defects``: drills with known defects (eccentricity 1.2 px, a chip 1.5 px deep on
edge 1, a burr 1.0 px on edge 2, a chip 1.2 px on the margin; image 220 x 220, margin
radius 90 px) across the same noise and blur levels; the largest errors of the chip and
burr depths, the lips' straightness and the eccentricity against the truth, the number of
notches missed and of departures reported where there is none, and the time of the defect
analysis as a ratio to the baseline pass of ``bench/_baseline.py`` (one numpy pass over the
radii of the edge points, measured in the same run).

Run:  python bench/bench_drill_images.py [--seeds 2] [--defects]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from tolerance.drill import measure_drill_image, render_drill  # noqa: E402

NOISE = (0.5, 1.0, 2.0, 5.0, 10.0)
BLUR = (0.7, 1.0, 1.5, 2.5)


def defects(seeds):
    import math

    from _baseline import baseline_seconds

    from tolerance.drill import Notch
    notches = (Notch("edge1", 45.0, 24.0, 1.5), Notch("edge2", 40.0, 20.0, 1.0, "burr"),
               Notch("margin", 90.0, 24.0, 1.2))
    print("| noise | blur | depth err px | straightness err px | eccentricity err px "
          "| missed | extra | defects s/image | ratio to baseline |")
    print("|---|---|---|---|---|---|---|---|---|")
    for noise in NOISE:
        for blur in BLUR:
            eD, eS, eE, miss, extra, ts, ratios = [], [], [], 0, 0, [], []
            for seed in range(seeds):
                r = render_drill(width=220, height=220, center=(110, 110), semi_axes=(90, 90),
                                 offset=18, chisel=8, corner_radii=(4, 4), noise=noise,
                                 blur=blur, seed=seed, eccentricity=(0.3, 1.2), notches=notches)
                t0 = time.perf_counter()
                m0 = measure_drill_image(r.image, defects=False)
                t1 = time.perf_counter()
                try:
                    m = measure_drill_image(r.image).measurement
                except Exception as exc:  # reported, not hidden
                    print(f"<!-- noise {noise} blur {blur} seed {seed}: {exc} -->")
                    continue
                t2 = time.perf_counter()
                dt = max((t2 - t1) - (t1 - t0), 0.0)
                ts.append(dt)
                ratios.append(dt / baseline_seconds(m0.parts.points))
                tr = r.truth
                label = {v["edge"]: k for k, v in tr["corners"].items()}
                found = list(m.defects.departures)
                for t in tr["defects"]["notches"]:
                    where = "margin" if t["where"] == "margin" else \
                        "edge " + label[1 if t["where"] == "edge1" else 2]
                    c = [d for d in found if d.where == where and d.kind == t["kind"]
                         and math.dist(d.point, t["point"]) < 0.5 * t["length_px"] + 3]
                    if not c:
                        miss += 1
                        continue
                    found.remove(c[0])
                    eD.append(abs(c[0].depth - t["depth_px"]))
                extra += len(found)
                for lip in tr["defects"]["lips"]:
                    s = next(s for s in m.defects.straightness if s.edge == label[lip["edge"]])
                    eS.append(abs(s.straightness - lip["straightness_px"]))
                eE.append(math.dist(m.defects.eccentricity.vector,
                                    tr["defects"]["eccentricity"]["vector"]))
            if not ts:
                print(f"| {noise} | {blur} | failed | | | | | | |")
                continue
            print(f"| {noise} | {blur} | {max(eD, default=float('nan')):.3f} | {max(eS):.3f} "
                  f"| {max(eE):.3f} | {miss} | {extra} | {np.mean(ts):.2f} "
                  f"| {np.median(ratios):.0f} |")
            sys.stdout.flush()


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--method", default="geometric")
    ap.add_argument("--defects", action="store_true")
    args = ap.parse_args(argv)
    if args.defects:
        return defects(args.seeds)
    print("| noise (grey levels, contrast 160) | blur sigma px | diameter err px | centre err px "
          "| corner seed 000 err px (A, C) | corner seed 001 err px (A, C) | s/image |")
    print("|---|---|---|---|---|---|---|")
    for noise in NOISE:
        for blur in BLUR:
            eD, eC, e0, e1, ts, fails = [], [], [], [], [], 0
            for seed in range(args.seeds):
                r = render_drill(noise=noise, blur=blur, seed=seed)
                t = time.perf_counter()
                try:
                    m = measure_drill_image(r.image, method=args.method).measurement
                except Exception as exc:  # reported, not hidden
                    fails += 1
                    print(f"<!-- noise {noise} blur {blur} seed {seed}: {exc} -->")
                    continue
                ts.append(time.perf_counter() - t)
                tr = r.truth
                eD.append(abs(m.diameter_px - tr["diameter_px"]))
                eC.append(float(np.hypot(*(np.array(m.center) - tr["center"]))))
                e0.append([abs(m.corners[k].seed000_px - tr["corners"][k]["seed000_px"]) for k in "AC"])
                e1.append([abs(m.corners[k].seed001_px - tr["corners"][k]["seed001_px"]) for k in "AC"])
            if not eD:
                print(f"| {noise} | {blur} | failed | | | | |")
                continue
            e0a, e1a = np.max(e0, axis=0), np.max(e1, axis=0)
            note = f" ({fails} failed)" if fails else ""
            print(f"| {noise} | {blur} | {max(eD):.4f} | {max(eC):.4f} | {e0a[0]:.3f}, {e0a[1]:.3f} "
                  f"| {e1a[0]:.3f}, {e1a[1]:.3f} | {np.mean(ts):.1f}{note} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
