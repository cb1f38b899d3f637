from sb3_gcslnf.gcsl.gcsl import GCSL
from sb3_gcslnf.gcsl.policies import GCSLActorPolicy, GCSLSoftmaxPolicy, MultiInputPolicy

__all__ = ["GCSL", "GCSLActorPolicy", "GCSLSoftmaxPolicy", "MultiInputPolicy"]
