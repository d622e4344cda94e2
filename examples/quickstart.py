"""marsim quickstart: run Table 1's condition #2 and plot its map rate.

    python examples/quickstart.py [--steps 3000] [--out runs/quickstart/map_rate.png]
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt

import marsim


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3000)
    # Under runs/ (as marsim run's examples write), not beside the sources.
    ap.add_argument("--out", default="runs/quickstart/map_rate.png")
    args = ap.parse_args()

    fig, ax = plt.subplots(figsize=(6, 3.5))
    for preset in marsim.presets():
        r = marsim.run(preset=preset, seed=1, steps=args.steps)
        ts = r.timeseries  # a polars DataFrame, the columns of timeseries.csv
        ax.plot(ts["step"], ts["map_rate"], label=f"#{preset}")
        print(f"preset {preset}: map rate {ts['map_rate'][-1]:.3f} after {args.steps} steps, digest {r.digest[:12]}")
    ax.set_xlabel("step (generation)")
    ax.set_ylabel("map rate")
    ax.set_ylim(0, 1)
    ax.legend(title="initial condition")
    fig.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
