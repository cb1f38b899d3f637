"""A benchmark beyond the paper: GCSL-NF, GCSL, SAC + HER and SAC + HER rewarded by p_phi on gymnasium-robotics'
standard goal tasks, each column built from the package's rl-zoo3 entry for the task (``hyperparams/<algo>.yml``),
which is what ``python -m sb3_gcslnf.zoo train`` gives a user.

- The columns: ``gcslnf`` and ``gcsl`` (their constructors' defaults; no reward read), ``her_sac`` (SB3's SAC +
  ``HerReplayBuffer`` rewarded by the task's sparse reward: rl-zoo3's SAC ``FetchReach-v1`` settings on Fetch, SAC's
  defaults with HER on the mazes, where rl-zoo3 has no entry) and ``her_sac_learned`` (the same SAC, its reward
  p_phi's, trained on the buffer's episodes: no reward function used).
- The budgets: the zoo's on Fetch Reach (20k env steps) and the U-maze (90k); 100k on the medium maze, a third of
  the zoo's 300k, for the cost (``BUDGETS``).
- The curve: every 5,000 env steps (and before the first), 30 greedy episodes from the reset seeds 10,000 onwards;
  the final evaluation: 100 greedy episodes from the reset seeds 20,000 onwards. Final distance and success as
  ``evaluate_final_distance`` reads them (||achieved_goal - desired_goal||; ``info['is_success']`` or
  ``info['success']``).
- Resumable: a checkpoint (model, replay buffer, VecNormalize statistics, the curve so far) every 10,000 env steps;
  a killed run continues from its newest one (a resumed run is not bit-identical to an uninterrupted one: the
  episode under way is dropped). One result file per finished run; a run whose file exists is skipped.

    python reproduction/benchmarks/standard_suite.py --env PointMaze_UMaze-v3 --algo gcslnf --seed 0
    python reproduction/benchmarks/standard_suite_report.py   # the table, the curves, the levels

Writes reproduction/benchmarks/results/standard_suite/<env>/<algo>__seed<seed>.json; one torch thread a run.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from gcslnf_reproduction.suite import ALGOS, TASKS, VARIANTS, run
from sb3_gcslnf.zoo import register_with_zoo
from sb3_gcslnf.zoo.suite import register_env

RESULTS = Path(__file__).parent / "results" / "standard_suite"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", choices=TASKS, required=True)
    parser.add_argument("--algo", choices=ALGOS, required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=None, help="env steps (default: the task's budget)")
    parser.add_argument("--variant", choices=VARIANTS, default="", help="GCSL-NF's options measured on the mazes")
    parser.add_argument("--results", type=Path, default=RESULTS)
    args = parser.parse_args()
    register_with_zoo()
    register_env(args.env)
    out = run(args.env, args.algo, args.seed, args.results, args.steps, args.variant)
    final = json.loads(out.read_text())["final"]
    print(f"{args.env} {args.algo} seed {args.seed}: final distance {final['distance']:.3f}, "
          f"success {final.get('is_success', float('nan')):.2f} ({out})")  # fmt: skip


if __name__ == "__main__":
    main()
