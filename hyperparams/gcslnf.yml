# GCSL-NF (the paper's sections 3 and 5.4.1). Every setting not written here is the constructor's default: the
# paper's where it gives one (appendix B), the measured choice where it is silent (the defaults table of the
# GCSL-NF docs page says why). n_timesteps: the budget of the paper's table row on the env.
#   python -m sb3_gcslnf.zoo train --algo gcslnf --env sb3_gcslnf/PointMass-v0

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

sb3_gcslnf/CarFourRoom-v0:
  <<: *long
  future_discount: 0.9  # hindsight goals nearer than uniform: measured on this row (the docs' sweeps)

sb3_gcslnf/FetchReach-v0: *long

sb3_gcslnf/FetchPush-v0: *long
