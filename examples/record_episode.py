"""Records an episode of a policy as a GIF (or an MP4), through the env's
``render_mode="rgb_array"`` frames and imageio.

    python examples/record_episode.py --policy paper --out runs/paper.gif
    python examples/record_episode.py --policy docs/marl/team_map/policy.zip --out runs/ppo.mp4

``--policy paper`` is the paper's own learning (eqs (8)-(9)) as the policy;
a path is a Stable-Baselines3 model saved by ``examples/marl_vs_evolution.py``
(``pip install stable-baselines3``, which brings PyTorch). The world is the
MARL comparison's: preset 2, ``evolution=True``, one held-out seed.
``--still FILE.png`` also writes the last frame. An ``.mp4`` needs
imageio-ffmpeg (``pip install imageio-ffmpeg``); a ``.gif`` needs nothing
more than the ``[examples]`` extra.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from marsim import env


def policy_of(name):
    """obs dict -> actions dict, for the paper's learning or a saved SB3 model."""
    if name == "paper":
        return lambda e, obs: e.paper_gains()
    try:
        from stable_baselines3 import PPO
    except ImportError:
        sys.exit("record_episode.py: a saved policy needs Stable-Baselines3: pip install stable-baselines3")
    if not Path(name).is_file():
        sys.exit(f"record_episode.py: no saved policy at {name} (allowed: paper, or a policy.zip)")
    model = PPO.load(name, device="cpu")

    def act(e, obs):
        agents = list(obs)
        a, _ = model.predict(np.stack([obs[x] for x in agents]), deterministic=True)
        hi = e.action_space(agents[0]).high
        return dict(zip(agents, np.clip(a, 0.0, hi)))

    return act


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--policy", default="paper", help="paper, or a Stable-Baselines3 policy.zip")
    ap.add_argument("--out", default="runs/episode.gif", help="a .gif or an .mp4")
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--every", type=int, default=30, help="a frame every N steps")
    ap.add_argument("--fps", type=int, default=20)
    ap.add_argument("--width", type=int, default=480)
    ap.add_argument("--seed", type=int, default=1001)
    ap.add_argument("--still", help="also write the last frame as this PNG")
    a = ap.parse_args()
    if a.every < 1 or a.steps < 1 or a.fps < 1:
        sys.exit("record_episode.py: --steps, --every and --fps must be at least 1")
    out = Path(a.out)
    if out.suffix not in (".gif", ".mp4"):
        sys.exit(f"record_episode.py: invalid value for --out: {out} (allowed: a .gif or .mp4 file)")
    import imageio.v3 as iio

    act = policy_of(a.policy)
    e = env.parallel_env(preset="2", seed=a.seed, max_steps=a.steps, evolution=True, render_mode="rgb_array")
    e.render_width = a.width
    obs, _ = e.reset(seed=a.seed)
    frames = [e.render()]
    for t in range(1, a.steps + 1):
        obs, *_ = e.step(act(e, obs))
        if t % a.every == 0 or t == a.steps:
            frames.append(e.render())
        if not e.agents:
            break
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix == ".gif":
        iio.imwrite(out, np.stack(frames), duration=1000 / a.fps, loop=0)
    else:
        try:
            iio.imwrite(out, np.stack(frames), fps=a.fps, plugin="pyav" if _has("av") else None)
        except Exception as err:  # no encoder: say how to get one
            sys.exit(f"record_episode.py: could not write {out} ({err}): pip install imageio-ffmpeg, or use .gif")
    if a.still:
        iio.imwrite(a.still, frames[-1])
    print(f"wrote {out}: {len(frames)} frames, steps 0-{e.step_count}, {a.fps} fps")


def _has(module):
    try:
        __import__(module)
        return True
    except ImportError:
        return False


if __name__ == "__main__":
    main()
