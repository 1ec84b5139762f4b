#!/usr/bin/env python3
"""Table and per-case error plots from `cloudrp slice --report` files of both methods:
both halves of the tolerance (scan -> part, part -> scan) per case and per layer.

Usage: compare_methods.py BENCH_DIR OUT_DIR "name synth points tol minl" ...
Writes OUT_DIR/compare-methods.md and OUT_DIR/compare-NAME.svg (plain SVG, no deps).
"""
import json
import os
import sys

THESIS = {  # chapter 4's figures: (layers, vertices) for WAS and ANSAS
    "sphere": ((67, 9923), (74, 11812)),
    "four-spheres": ((76, 18419), (88, 21306)),
    "trihedron": ((71, 8875), (None, None)),
}


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def plot(name, tol, reports, path):
    W, H, L, R, T, B = 720, 360, 70, 20, 30, 50
    series = []
    zmax, emax = 1e-9, tol * 1.2
    for method, color in (("was", "#1f77b4"), ("ansas", "#d62728")):
        r = reports.get(method)
        if not r:
            continue
        for key, dash in (("err_3d", ""), ("part_err", "5,3")):
            xs, ys = [], []
            for l in r["layers"]:
                e = l.get(key)
                e = e if e is not None else 0.0
                xs += [l["z_bottom"], l["z_top"]]
                ys += [e, e]
                zmax = max(zmax, l["z_top"])
                emax = max(emax, e)
            series.append((method, key, color, dash, xs, ys))
    sx = lambda z: L + (W - L - R) * z / zmax
    sy = lambda e: H - B - (H - T - B) * e / emax
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W/2}" y="18" text-anchor="middle">{name}: both halves per layer (mm) against z (mm), eps = {tol}</text>',
           f'<line x1="{L}" y1="{H-B}" x2="{W-R}" y2="{H-B}" stroke="black"/>',
           f'<line x1="{L}" y1="{T}" x2="{L}" y2="{H-B}" stroke="black"/>',
           f'<line x1="{L}" y1="{sy(tol):.1f}" x2="{W-R}" y2="{sy(tol):.1f}" stroke="#888" stroke-dasharray="4,3"/>',
           f'<text x="{W-R}" y="{sy(tol)-4:.1f}" text-anchor="end" fill="#555">eps</text>']
    for i in range(6):
        z, e = zmax * i / 5, emax * i / 5
        out.append(f'<text x="{sx(z):.1f}" y="{H-B+16}" text-anchor="middle">{z:.2f}</text>')
        out.append(f'<text x="{L-6}" y="{sy(e)+4:.1f}" text-anchor="end">{e:.3f}</text>')
    for k, (method, key, color, dash, xs, ys) in enumerate(series):
        pts = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in zip(xs, ys))
        style = f' stroke-dasharray="{dash}"' if dash else ""
        out.append(f'<polyline fill="none" stroke="{color}" stroke-width="1.5"{style} points="{pts}"/>')
        label = f'{method.upper()} {"scan → part" if key == "err_3d" else "part → scan (dashed)"}'
        out.append(f'<text x="{L+10+230*(k%2)}" y="{T+14+14*(k//2)}" fill="{color}">{label}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    bench, out = sys.argv[1], sys.argv[2]
    rows = ["| case | eps | method | layers | vertices | scan → part | points > eps | part → scan | surface > eps | "
            "holds both | time (s) | thesis layers / vertices |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for spec in sys.argv[3:]:
        name, _, _, tol, _ = spec.split()
        reports = {}
        for m in ("was", "ansas"):
            r = load(os.path.join(bench, f"{name}-{m}.json"))
            if r:
                reports[m] = r
                t = r["totals"]
                th = THESIS.get(name, ((None, None), (None, None)))[0 if m == "was" else 1]
                thesis = f"{th[0]} / {th[1]}" if th[0] else "—"
                both = "yes" if t["points_over_tol"] == 0 and t["part_to_scan_within_tol"] else "**no**"
                rows.append(f'| {name} | {tol} | {m.upper()} | {t["layers"]} | {t["vertices"]} | {t["max_err_3d"]:.4f} | '
                            f'{t["points_over_tol"]} | {t["part_err_max"]:.4f} | {100 * t["part_over_fraction"]:.2f} % | '
                            f'{both} | {r["times_s"]["total"]:.2f} | {thesis} |')
            else:
                rows.append(f"| {name} | {tol} | {m.upper()} | failed | | | | | | | | |")
        plot(name, float(tol), reports, os.path.join(out, f"compare-{name}.svg"))
    text = ["# WAS against ANSAS", "",
            "Both methods share the thickness search and the measure of both halves of the tolerance",
            "(scan → part: every cloud point's true 3D distance to the part's surface; part → scan:",
            "the part's surface — walls over each slab's full height, caps, platform, top — against",
            "the scanned surface; `docs/slicing.md`); only the contour construction differs (thesis",
            "ch. 2 vs ch. 3). Made by `bench/compare_methods.sh`; times are wall-clock on the machine",
            "that ran it. Plots: `compare-CASE.svg`, both halves per layer for both methods.", ""] + rows + [""]
    with open(os.path.join(out, "compare-methods.md"), "w") as f:
        f.write("\n".join(text))


if __name__ == "__main__":
    main()
