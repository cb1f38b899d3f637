# GCSL (the paper's appendix A). Every setting not written here is the constructor's default
# (its docs page says why). n_timesteps: the budget of the paper's table row on the env.
#   python -m sb3_gcslnf.zoo train --algo gcsl --env sb3_gcslnf/PointMass-v0

sb3_gcslnf/PointMass-v0: &defaults
  n_timesteps: 30000
  policy: MultiInputPolicy
  monitor_kwargs: "dict(info_keywords=('is_success', 'distance'))"

sb3_gcslnf/PointMassObstacle-v0: *defaults

sb3_gcslnf/FourRoom-v0: *defaults

sb3_gcslnf/LidarNav-v0: &long
  <<: *defaults
  n_timesteps: 50000

sb3_gcslnf/Pusher-v0: *long

sb3_gcslnf/CarPointMass-v0: *long

sb3_gcslnf/CarFourRoom-v0: *long

sb3_gcslnf/FetchReach-v0: *long

sb3_gcslnf/FetchPush-v0: *long

# gymnasium-robotics' goal tasks under their own ids (the zoo imports gymnasium-robotics when --env names one): the
# constructor's defaults, as above, but for the random warm-up on the mazes: the paper's 200 random episodes are
# 10000 steps at T = 50 (half of Fetch Reach's budget here), and the mazes keep those 10000 steps rather than 200 of
# their longer episodes (60000 of PointMaze_UMaze's 90000). The tasks' rewards are never read. The success of an episode is the task's own:
# info['is_success'] on Fetch, info['success'] on the mazes (monitor.csv records it). n_timesteps: the same budget
# for every column of the task (her_tqc.yml, her_sac.yml, her_sac_learned.yml): rl-zoo3's TQC + HER budget on Fetch
# (its FetchReach-v1, FetchPush-v1, FetchSlide-v1, FetchPickAndPlace-v1 entries), a round number of episodes on the
# mazes, where rl-zoo3 has none (300, 500 and 1500 episodes; not tuned).
#   python -m sb3_gcslnf.zoo train --algo gcsl --env PointMaze_UMaze-v3

FetchReach-v4: &fetch
  n_timesteps: 20000
  policy: MultiInputPolicy
  monitor_kwargs: "dict(info_keywords=('is_success',))"

FetchPush-v4: &fetch_long
  <<: *fetch
  n_timesteps: 1000000

FetchSlide-v4:
  <<: *fetch
  n_timesteps: 3000000

FetchPickAndPlace-v4: *fetch_long

PointMaze_UMaze-v3: &maze
  n_timesteps: 90000
  policy: MultiInputPolicy
  random_episodes: 33  # 9900 steps of T = 300
  monitor_kwargs: "dict(info_keywords=('success',))"

PointMaze_Medium-v3:
  <<: *maze
  n_timesteps: 300000
  random_episodes: 17  # 10200 steps of T = 600

AntMaze_UMaze-v5:
  <<: *maze
  n_timesteps: 1050000
  random_episodes: 14  # 9800 steps of T = 700
