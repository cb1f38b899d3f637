"""The named settings that the sweeps measure (``reproduction/benchmarks/sweep.py``): algorithm -> variant -> constructor
arguments, and under ``"env"`` the env's (an env reading). "default" is the package's defaults; ``VARIANTS`` run
when no variant is named, ``NAMED_ONLY`` when named, and every reading of ``readings.READINGS`` by its name."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.noise import NormalActionNoise

from gcslnf_reproduction.readings import READINGS
from gcslnf_reproduction.spec import RunSpec
from sb3_gcslnf.her.her import HER_KWARGS

GCSLNF_RATE = {"train_freq": 4, "gradient_steps": 1}  # GCSL-NF's update rate: one update per 4 env steps
CRL_TUNED = {"learning_rate": 3e-4, "future_discount": 0.9, **GCSLNF_RATE}
ENV = "env"  # a variant's key for the env's keyword arguments (an env reading), beside the constructor arguments
# algorithm -> variant -> constructor arguments (and under "env" the env's); "default" is the package's defaults
VARIANTS: dict[str, dict[str, dict]] = {
    "gcslnf": {
        "default": {},
        "batch512": {"batch_size": 512},  # Q: 256 hindsight + 256 original-goal rows; p_phi: 170 x 3 pairs
        "threshold2": {"distance_kwargs": {"threshold": 2}},  # Fetch: 5 steps of up to 5 cm span 5x its 5 cm success radius
        "threshold10": {"distance_kwargs": {"threshold": 10}},
        "threshold15": {"distance_kwargs": {"threshold": 15}},
        "threshold25": {"distance_kwargs": {"threshold": 25}},
        "gamma099": {"gamma": 0.99},
        # the greedy action shares collapse (an action greedy on 1-2% of probes for a whole run): does the
        # regularisation of eq. 2, which pushes every action down on every hindsight row, keep it there?
        "alpha005": {"alpha": 0.05},
        "alpha0": {"alpha": 0.0},
        # the compute a step costs (the default: one update per 4 env steps)
        "every_step": {"train_freq": 1, "gradient_steps": -1},  # the default before the train_freq sweep
        "train_freq2": {"train_freq": 2, "gradient_steps": 1},
        "train_freq4": GCSLNF_RATE,
        "train_freq8": {"train_freq": 8, "gradient_steps": 1},
        "batch128": {"batch_size": 128},
        "distance_every2": {"distance_interval": 2},  # p_phi costs about as much as Q per step
        # the batch split and the hindsight offset, which the paper leaves open
        "original25": {"original_batch_fraction": 0.25},
        "original75": {"original_batch_fraction": 0.75},
        # hindsight goals i - t uniform (the default before sweeps/gcslnf_uniform_offsets; now 0.9^(i-t-1))
        "uniform": {"future_discount": None},
        "geometric09": {"future_discount": 0.9},  # the Discrete default, on the Box rows
        "geometric095": {"future_discount": 0.95},  # the cars: between 0.9 (four-room's choice) and uniform (parking's)
        "pairs768": {"distance_kwargs": {"pairs_per_step": 768}},  # p_phi: 256 anchors x 3 pairs per step
        "near_weight2": {"distance_kwargs": {"term_weights": (2.0, 1.0, 1.0)}},  # eq. 9's D+ term counts twice
    },
    "her_a2c": {  # the first sweep, from eq. 15 as written, is in sweeps/her_a2c_eq15
        "default": {},  # importance ratios truncated at 1
        "eq15": {"importance_clip": None},  # eq. 15 as written: the softmax collapses
        "entropy001": {"ent_coef": 0.01},
        "normalized": {"normalize_advantage": True},
    },
    "her_ddpg": {  # Fetch Reach: the greedy actor saturates at a corner of [-1, 1]^4 by 2.5k steps (0.94-1.25 away)
        "default": {},
        "gamma098": {"gamma": 0.98},  # 1 - 1/T, the original HER's discount
        "start1k": {"learning_starts": 1_000},  # uniform random actions for 20 episodes before the first update
        "start5k": {"learning_starts": 5_000},
        "lr3e4": {"learning_rate": 3e-4},
        "relu256": {"policy_kwargs": {"net_arch": [256, 256, 256]}},  # the original HER's network (ReLU, SB3's default)
        "relu256_start1k": {"policy_kwargs": {"net_arch": [256, 256, 256]}, "learning_starts": 1_000},
    },
    "gcsl": {
        "default": {},  # hindsight offsets uniform
        "geometric09": {"future_discount": 0.9},  # hindsight goals nearer, as GCSL-NF's Discrete default
        "train_freq4": GCSLNF_RATE,  # the default: one update per env step
    },
    "her_dqn": {  # the paper's HER DQN; the calibration runs it on the env readings
        "default": {},
        "train_freq4": GCSLNF_RATE,  # the default: one update per env step
    },
    "her_dqn_learned": {  # how p_phi's proximity p becomes HER's reward (LearnedRewardHerReplayBuffer's reward_form)
        "default": {},  # log p
        "proximity_minus_one": {"replay_buffer_kwargs": {**HER_KWARGS, "reward_form": "proximity_minus_one"}},  # p - 1
        "threshold": {"replay_buffer_kwargs": {**HER_KWARGS, "reward_form": "threshold"}},  # -1 where p < 1/2, else 0
    },
    "wgcsl": {  # appendix A states the exception "except Point Mass Navigation with Initial Bias" for GCSL only
        "default": {},  # 200 random trajectories first, in every row (appendix A's W-GCSL paragraph)
        "no_random_start": {"random_episodes": 0},  # GCSL's exception on the initial-bias row applied to W-GCSL too
        "train_freq4": GCSLNF_RATE,  # the default: one update per env step
    },
    "crl": {  # what the paper's appendix A leaves open; the first sweep is in sweeps/crl_lr1e3_uniform
        "default": {},  # Adam 3e-4, goals weighted 0.5^(k-1); the other variants were run from Adam 1e-3, uniform goals
        "repr16": {"policy_kwargs": {"representation_dim": 16}},
        "repr256": {"policy_kwargs": {"representation_dim": 256}},
        "lr3e4": {"learning_rate": 3e-4},
        "logsumexp001": {"logsumexp_coef": 0.01},
        "random_start": {"learning_starts": 10_000},  # 200 random trajectories first, as GCSL and W-GCSL (appendix A)
        "geometric099": {"future_discount": 0.99},  # goals k steps ahead with weight 0.99^k, as the original CRL
        "geometric09": {"future_discount": 0.9},  # the same, mean 10 steps ahead: a more local critic
        "train_freq4": GCSLNF_RATE,
        "softmax1": {"policy_kwargs": {"sampling_temperature": 1.0}},  # collect with a ~ softmax(f(s, ., g))
        # the greedy action flips between evaluations (curves jump by 0.05-0.1): slower and more local critics
        "lr1e4": {"learning_rate": 1e-4},
        "lr3e4_geometric09": {"learning_rate": 3e-4, "future_discount": 0.9},
        "lr3e4_geometric05": {"learning_rate": 3e-4, "future_discount": 0.5},
        "geometric05": {"future_discount": 0.5},
        # the three best single changes together, without and with softmax collection
        "tuned": CRL_TUNED,
        "tuned_softmax1": {**CRL_TUNED, "policy_kwargs": {"sampling_temperature": 1.0}},
    },
}


# variants run only when named (--variants): section 6 of the paper, env readings
BRAKE_STOP = {ENV: READINGS["car_four_room"]["brake_stop"]}
# observations and goals scaled by their running mean and std (clipped), for the policy and for p_phi
NORMALIZED = {"policy_kwargs": {"normalize_inputs": True}, "distance_kwargs": {"normalize_inputs": True}}
NAMED_ONLY: dict[str, dict[str, dict]] = {
    "gcsl": {
        "brake_stop_geometric09": {**BRAKE_STOP, "future_discount": 0.9},
    },
    "gcslnf": {
        "brake_stop_geometric09": {**BRAKE_STOP, "future_discount": 0.9},
        "positive_only": {"beta_original": 0.0},  # figure 7: relabelled goals only
        "original_only": {"beta_plus": 0.0},  # figure 7: original goals only
        "simclr_tt": {"distance_class": "simclr_tt"},  # figures 8, 9
        "successor": {"distance_class": "successor"},
        # the continuous variant's open choices (Box rows only: car point mass, car four-room)
        "delay2": {"policy_delay": 2},
        "tau005": {"tau": 0.005},
        "negatives4": {"policy_kwargs": {"random_negatives": 4}},
        "action_l2": {"policy_kwargs": {"action_l2": 1.0}},  # the original HER's weight: keeps the actor's tanh off its bounds
        "noise01": {"action_noise": NormalActionNoise(np.zeros(4), np.full(4, 0.1))},  # the cars' 4-D actions (gas, brake)
        # the actor's saturation on Fetch: inputs scaled (the default on Fetch's unbounded spaces), raw (the default
        # before, and on bounded spaces), the tanh pulled off its bounds, or no tanh
        "normalized": NORMALIZED,
        "raw_inputs": {"policy_kwargs": {"normalize_inputs": False}, "distance_kwargs": {"normalize_inputs": False}},
        "pre_tanh_l2": {"policy_kwargs": {"pre_tanh_l2": 0.01}},  # 0.01 u^2 = 0.25 at the |u| = 5 of a saturated actor
        "clip": {"policy_kwargs": {"actor_bound": "clip"}},
        "normalized_pre_tanh_l2": {**NORMALIZED, "policy_kwargs": {"normalize_inputs": True, "pre_tanh_l2": 0.01}},
    },
}


def settings(algo: str) -> dict[str, dict]:
    """Every variant of ``algo``: the sweep's, those run only when named, and every env reading of the calibration
    (``gcslnf_reproduction.readings``) by its name."""
    readings = {name: {ENV: kwargs} for row in READINGS.values() for name, kwargs in row.items() if name != "default"}
    return {**readings, **VARIANTS.get(algo, {}), **NAMED_ONLY.get(algo, {})}


def variant_spec(algo: str, row: str, name: str, seed: int, steps: int, keep_model: bool = False) -> RunSpec:
    """The run of ``algo``'s variant ``name`` on ``row``: its constructor arguments as overrides, its env
    arguments (an env reading) as the env's."""
    variant = settings(algo)[name]
    return RunSpec(
        algo,
        row,
        seed,
        steps,
        variant="" if name == "default" else name,
        overrides=tuple((key, value) for key, value in variant.items() if key != ENV),
        keep_model=keep_model,
        env_overrides=tuple(variant.get(ENV, {}).items()),
    )
