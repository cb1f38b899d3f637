# SB3's SAC + HerReplayBuffer on gymnasium-robotics' goal tasks (a column of the zoo's, beside the paper's; the zoo
# trains it as sb3_gcslnf.her.LearnedRewardSAC, SB3's SAC with its inputs checked), rewarded by the task's own sparse
# reward (-1 until the goal on Fetch, 1 at the goal on the mazes). What is not written here is SAC's default, or HER's
# (4 goals relabelled per transition, "future"). learning_starts: at least two episodes (HER samples finished
# episodes only). n_timesteps: the budget every column of the task has (gcslnf.yml says which).
#   python -m sb3_gcslnf.zoo train --algo her_sac --env FetchReach-v4

FetchReach-v4:  # rl-zoo3's SAC FetchReach-v1 entry (its sac.yml)
  n_timesteps: 20000
  policy: MultiInputPolicy
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.001
  gamma: 0.95
  learning_starts: 1000
  normalize: true  # observations and rewards through VecNormalize
  policy_kwargs: "dict(net_arch=[64, 64])"
  monitor_kwargs: "dict(info_keywords=('is_success',))"

# Push, Slide, Pick and Place: rl-zoo3 has no SAC entry; its TQC one, which it shares between these tasks and the
# Panda ones (tqc.yml, FetchPush-v1), whose every setting is one of SAC's (TQC is SAC with quantile critics)
FetchPush-v4: &fetch_push
  n_timesteps: 1000000
  policy: MultiInputPolicy
  replay_buffer_class: HerReplayBuffer
  learning_rate: 0.001
  batch_size: 2048
  gamma: 0.95
  tau: 0.05
  policy_kwargs: "dict(net_arch=[512, 512, 512])"  # and SAC's 2 critics
  monitor_kwargs: "dict(info_keywords=('is_success',))"
  # learning_starts: SAC's 100, two episodes of T = 50

FetchSlide-v4:
  <<: *fetch_push
  n_timesteps: 3000000

FetchPickAndPlace-v4: *fetch_push

# the mazes: rl-zoo3 has no entry; SAC's defaults with HER
PointMaze_UMaze-v3: &maze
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
