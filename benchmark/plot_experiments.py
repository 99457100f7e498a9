#!/usr/bin/python3
"""Per-frame curves like the paper's Figs. 10/11 from bench_experiments' CSVs.

Usage: /usr/bin/python3 benchmark/plot_experiments.py EXPERIMENTS_DIR
Writes SET-frames.png beside each SET.csv: relative Hausdorff distance (left)
and mean corner-angle deviation (right) against pose index, one curve per method.
Needs Debian's python3-matplotlib.
"""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"reference": ("tab:blue", "-"), "average": ("tab:purple", ":"), "max": ("tab:green", "-"),
         "exact-max": ("tab:olive", "--")}


def plot(csv_path):
    rows = list(csv.DictReader(open(csv_path)))
    methods = {}
    for r in rows:
        methods.setdefault(r["method"], []).append(r)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 3.8))
    for name, rs in methods.items():
        rs.sort(key=lambda r: int(r["pose"]))
        combine, _, metric = name.partition("/")
        colour, line = STYLE.get(combine, ("tab:gray", "-."))
        width = 2.0 if metric == "shape" else 1.0
        pose = [int(r["pose"]) for r in rs]
        left.plot(pose, [float(r["hausdorff_relative"]) for r in rs], line, color=colour, lw=width,
                  alpha=1.0 if metric == "shape" else 0.6, label=f"{name} ({rs[0]['faces']} f)")
        right.plot(pose, [float(r["corner_angle_deviation_mean_deg"]) for r in rs], line, color=colour, lw=width,
                   alpha=1.0 if metric == "shape" else 0.6)
    left.set_xlabel("pose")
    left.set_ylabel("Hausdorff distance / bbox diagonal")
    right.set_xlabel("pose")
    right.set_ylabel("mean |corner angle - 90°| (deg)")
    left.legend(fontsize=7, ncol=2)
    fig.suptitle(csv_path.stem + ": thin lines euclidean metric, thick lines shape metric")
    fig.tight_layout()
    out = csv_path.with_name(csv_path.stem + "-frames.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


def main():
    folder = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "experiments")
    for csv_path in sorted(folder.glob("*.csv")):
        plot(csv_path)


if __name__ == "__main__":
    main()
