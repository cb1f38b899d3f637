# SB3's SAC + HER rewarded by the learned distance p_phi instead of the task's reward (a column of the zoo's, beside
# the paper's): LearnedRewardHerReplayBuffer (SB3's relabelling, p_phi trained online, reward log p); the zoo trains
# it as sb3_gcslnf.her.LearnedRewardSAC, which saves p_phi with the model. The task's reward is never read. Every
# other setting is her_sac.yml's, entry by entry, so the two columns differ by the reward alone; what is not written
# here is SAC's default, or the buffer's. n_timesteps: the budget every column of the task has (gcslnf.yml).
#   python -m sb3_gcslnf.zoo train --algo her_sac_learned --env PointMaze_UMaze-v3

FetchReach-v4:  # her_sac.yml's: rl-zoo3's SAC FetchReach-v1 entry (its sac.yml)
  n_timesteps: 20000
  policy: MultiInputPolicy
  replay_buffer_class: LearnedRewardHerReplayBuffer
  learning_rate: 0.001
  gamma: 0.95
  learning_starts: 1000
  normalize: true  # observations through VecNormalize (its rewards too, which p_phi's replace)
  policy_kwargs: "dict(net_arch=[64, 64])"
  monitor_kwargs: "dict(info_keywords=('is_success',))"

# Push, Slide, Pick and Place: rl-zoo3 has no SAC entry; its TQC one, which it shares between these tasks and the
# Panda ones (tqc.yml, FetchPush-v1), whose every setting is one of SAC's (TQC is SAC with quantile critics)
FetchPush-v4: &fetch_push
  n_timesteps: 1000000
  policy: MultiInputPolicy
  replay_buffer_class: LearnedRewardHerReplayBuffer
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
  replay_buffer_class: LearnedRewardHerReplayBuffer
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
