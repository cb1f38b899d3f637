#!/usr/bin/env bash
# The rl-zoo3 launcher on gymnasium-robotics' PointMaze_UMaze-v3: GCSL-NF trained with the package's entry
# (hyperparams/gcslnf.yml), evaluated by the greedy final distance along the way, played back without a window
# (rl-zoo3's summary, then the final distance and success), its learning curve by final distance, and a short
# hyperparameter search that minimises the final distance. The zoo imports gymnasium-robotics itself when --env
# names one of its ids, and sets one torch thread per run (configure_torch_for_small_networks(1)).
#
#   pip install 'sb3-gcslnf[robotics,zoo]'
#   bash examples/zoo_point_maze.sh                         # STEPS=90000 (the zoo's budget), TRIALS=10
#   STEPS=3000 TRIALS=2 EPISODES=2 bash examples/zoo_point_maze.sh   # a quick look
#
# Everything lands under $LOGS (default logs/): logs/gcslnf/PointMaze_UMaze-v3_<n>/ (model, best_model.zip,
# evaluations.npz, monitor), logs/gcslnf_PointMaze_UMaze-v3_final_distance.png, logs/search/gcslnf/report_*.csv.
set -euo pipefail

STEPS=${STEPS:-90000}       # env steps of training; the search's trials get a third of it each
TRIALS=${TRIALS:-10}        # trials of the search
EPISODES=${EPISODES:-10}    # greedy episodes per evaluation (T = 300 steps each)
LOGS=${LOGS:-logs}
PYTHON=${PYTHON:-python}
ENV=PointMaze_UMaze-v3

zoo() { "$PYTHON" -m sb3_gcslnf.zoo "$@"; }

# train: 4 evaluations by the greedy final distance (the closest model is kept as best_model.zip)
zoo train --algo gcslnf --env "$ENV" -n "$STEPS" --eval-freq $((STEPS / 4)) --eval-episodes "$EPISODES" \
  -f "$LOGS" --seed 0
# enjoy: the last run, EPISODES episodes, no window
zoo enjoy --algo gcslnf --env "$ENV" -f "$LOGS" --no-render -n $((300 * EPISODES))
# the learning curves of every run of gcslnf on the env under $LOGS, by final distance
zoo plot --algo gcslnf --env "$ENV" -f "$LOGS"
# optimize: Optuna over GCSL-NF's search space (sb3_gcslnf/zoo/samplers.py), by minus the final distance
zoo optimize --algo gcslnf --env "$ENV" -n $((STEPS / 3)) --n-trials "$TRIALS" --n-evaluations 2 \
  --eval-episodes "$EPISODES" -f "$LOGS/search" --no-optim-plots --seed 0
