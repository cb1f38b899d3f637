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

# gymnasium-robotics' goal tasks under their own ids, rewarded by the task's own sparse reward (-1 until the goal on
# Fetch, 1 at the goal on the mazes), as rl-zoo3 trains them. Fetch: rl-zoo3's TQC entries for the -v1 tasks
# carried to -v4 (FetchReach-v1; FetchPush-v1, which its FetchSlide-v1 and FetchPickAndPlace-v1 share). The mazes:
# rl-zoo3 has no entry; TQC's defaults with HER, learning_starts two episodes. n_timesteps: the budget every column
# of the task has (gcslnf.yml says which).
#   python -m sb3_gcslnf.zoo train --algo her_tqc --env FetchPush-v4

FetchReach-v4:  # rl-zoo3's FetchReach-v1
  n_timesteps: 20000
  policy: MultiInputPolicy
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.001
  gamma: 0.95
  learning_starts: 1000
  normalize: true  # observations and rewards through VecNormalize
  policy_kwargs: "dict(net_arch=[64, 64], n_critics=1)"
  monitor_kwargs: "dict(info_keywords=('is_success',))"

FetchPush-v4: &fetch_push  # rl-zoo3's FetchPush-v1
  n_timesteps: 1000000
  policy: MultiInputPolicy
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.001
  batch_size: 2048
  gamma: 0.95
  tau: 0.05
  policy_kwargs: "dict(net_arch=[512, 512, 512])"  # and TQC's 2 critics
  monitor_kwargs: "dict(info_keywords=('is_success',))"
  # learning_starts: TQC's 100, two episodes of T = 50

FetchSlide-v4:  # rl-zoo3's FetchSlide-v1
  <<: *fetch_push
  n_timesteps: 3000000

FetchPickAndPlace-v4: *fetch_push  # rl-zoo3's FetchPickAndPlace-v1

PointMaze_UMaze-v3: &maze  # TQC's defaults with HER
  n_timesteps: 90000
  policy: MultiInputPolicy
  replay_buffer_class: HerReplayBuffer
  learning_starts: 600  # two episodes of T = 300
  monitor_kwargs: "dict(info_keywords=('success',))"

PointMaze_Medium-v3:
  <<: *maze
  n_timesteps: 300000
  learning_starts: 1200  # T = 600

AntMaze_UMaze-v5:
  <<: *maze
  n_timesteps: 1050000
  learning_starts: 1400  # T = 700
