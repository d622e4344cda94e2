#!/usr/bin/env bash
# The whole calibration search of issue 9, from a clone: build marsim,
# install the pinned Python tools in a venv, run (or resume) the Optuna
# study, validate its best candidates on held-out seeds, and measure the
# sensitivity of each claim (SALib Morris). Every step resumes or is cheap
# to repeat; the study itself resumes from results/study.db after a kill.
set -euo pipefail
cd "$(dirname "$0")"
TRIALS="${TRIALS:-600}"
( cd ../../.. && cargo build --release -p marsim-cli --no-default-features )
export MARSIM="$(cd ../../.. && pwd)/target/release/marsim"
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
  .venv/bin/pip install -q -r requirements.txt
fi
.venv/bin/python study.py --trials "$TRIALS"
.venv/bin/python validate.py --top 5
.venv/bin/python morris.py --trajectories 10
