"""How long the agents' id order keeps walking the field tile by tile,
and how crowded the agents grow (issue 33).

A tiled world's agents start tile-major (`Tiling::tile_of_agent`): ids
0-19 in the first tile, 20-39 in the next, and so on, so sensing and
moving them in id order read the walls and cells of one tile at a time.
As the agents walk, the order mixes. This runs one tiled world with
`agents.csv` rows every few steps and prints, for each written step, the
share of consecutive ids that stand in the same tile: 0.95 at the start
(19 of each 20), and about 1 / (NX NY) if the order were random. Beside
it, the mean number of other agents within the perception range
(`collision.perception_range`) of an agent: the candidates that the
gather, the sonar and the move test grow with it.

    python3 benchmarks/tile_order.py MARSIM [--tiles 20,25] [--agents 10000] [--steps 450] [--every 50]

A run of 450 steps of 10 000 agents takes about 10 s. Exit status 0, or 2
for a bad argument or a failed run.
"""

import argparse
import csv
import os
import subprocess
import sys
import tempfile
import tomllib
from collections import defaultdict

Point = tuple[float, float]


def positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} is not at least 1")
    return n


def tiles(text: str) -> tuple[int, int]:
    parts = text.split(",")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"{text!r} is not NX,NY (e.g. 20,25)")
    nx, ny = (positive(p) for p in parts)
    return nx, ny


def run(cmd: list[str]) -> str:
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        print(f"tile_order.py: {' '.join(cmd)} failed (exit {done.returncode})", file=sys.stderr)
        sys.exit(2)
    return done.stdout


def neighbours(points: list[Point], reach: float) -> float:
    """The mean number of other points within `reach` of a point, through
    a grid of cells of side `reach` (no all-pairs loop)."""
    cells: dict[tuple[int, int], list[Point]] = defaultdict(list)
    for x, y in points:
        cells[(int(x // reach), int(y // reach))].append((x, y))
    r2, found = reach * reach, 0
    for x, y in points:
        cx, cy = int(x // reach), int(y // reach)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for qx, qy in cells.get((cx + dx, cy + dy), ()):
                    found += (qx - x) ** 2 + (qy - y) ** 2 <= r2
    # Each point found itself once.
    return (found - len(points)) / max(len(points), 1)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("marsim", help="the marsim binary")
    ap.add_argument("--tiles", type=tiles, default=(20, 25), help="NX,NY (default 20,25)")
    ap.add_argument("--agents", type=positive, default=10000)
    ap.add_argument("--steps", type=positive, default=450)
    ap.add_argument("--every", type=positive, default=50, help="agents.csv every N steps")
    args = ap.parse_args()
    if not (os.path.isfile(args.marsim) and os.access(args.marsim, os.X_OK)):
        ap.error(f"marsim: {args.marsim!r} is not an executable file")

    nx, ny = args.tiles
    world = ["--preset", "2", "--set", f"field.tiles=[{nx},{ny}]"]
    config = tomllib.loads(run([args.marsim, "config", *world]))
    width, height = config["field"]["width"], config["field"]["height"]
    reach = config["collision"]["perception_range"]

    at: dict[int, dict[int, Point]] = defaultdict(dict)
    with tempfile.TemporaryDirectory() as out:
        run([args.marsim, "run", *world, "--agents", str(args.agents),
             "--steps", str(args.steps), "--agents-every", str(args.every),
             "--threads", "1", "--quiet", "--out", out])
        with open(os.path.join(out, "agents.csv"), newline="") as f:
            for row in csv.DictReader(f):
                at[int(row["step"])][int(row["agent"])] = (float(row["x"]), float(row["y"]))

    print(f"{args.agents} agents on {nx} x {ny} tiles of {width:g} x {height:g} u")
    print(f"step  consecutive ids in one tile  others within {reach:g} u")
    for step in sorted(at):
        ids = sorted(at[step])
        tile = {a: (int(at[step][a][0] // width), int(at[step][a][1] // height)) for a in ids}
        same = sum(tile[a] == tile[b] for a, b in zip(ids, ids[1:]))
        near = neighbours(list(at[step].values()), reach)
        print(f"{step:>4}  {same / max(len(ids) - 1, 1):>28.3f}  {near:>17.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
