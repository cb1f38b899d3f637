from sb3_gcslnf.gcsl.gcsl import GCSL
from sb3_gcslnf.gcsl.policies import GoalActorPolicy

__all__ = ["GCSL", "GoalActorPolicy"]
