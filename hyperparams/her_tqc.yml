# sb3-contrib's TQC + HerReplayBuffer with rl-zoo3's TQC settings (an extra column, not the paper's): its
# FetchReach-v1 entry where the agent reaches a goal, its FetchPush-v1 entry on Fetch Push (tqc.yml), each with
# learning_starts at least two episodes (HER samples finished episodes only). Rewarded by the env's -||s - g||.
# What is not written here is TQC's default. n_timesteps: the budget of the paper's table row on the env.
#   python -m sb3_gcslnf.zoo train --algo her_tqc --env sb3_gcslnf/FetchReach-v0

sb3_gcslnf/CarPointMass-v0: &reach  # rl-zoo3's FetchReach-v1
  n_timesteps: 50000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.001
  gamma: 0.95
  learning_starts: 1000
  normalize: true  # observations and rewards through VecNormalize
  policy_kwargs: "dict(net_arch=[64, 64], n_critics=1)"
  monitor_kwargs: "dict(info_keywords=('is_success', 'distance'))"

sb3_gcslnf/CarFourRoom-v0: *reach

sb3_gcslnf/FetchReach-v0: *reach

sb3_gcslnf/FetchPush-v0:  # rl-zoo3's FetchPush-v1
  n_timesteps: 50000
  policy: MultiInputPolicy
  env_kwargs:
    reward_type: l2
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.001
  batch_size: 2048
  gamma: 0.95
  tau: 0.05
  policy_kwargs: "dict(net_arch=[512, 512, 512])"  # and TQC's 2 critics
  monitor_kwargs: "dict(info_keywords=('is_success', 'distance'))"
  # learning_starts: TQC's 100, two episodes of T = 50
