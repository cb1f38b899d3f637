# HER A2C (the paper's appendix A, eq. 15-16), Discrete actions. Every setting not written here is the
# constructor's default (its docs page says why). n_timesteps: the budget of the paper's table row on the env.
#   python -m sb3_gcslnf.zoo train --algo her_a2c --env sb3_gcslnf/PointMass-v0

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
