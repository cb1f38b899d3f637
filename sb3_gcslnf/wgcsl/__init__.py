from sb3_gcslnf.wgcsl.policies import WGCSLPolicy
from sb3_gcslnf.wgcsl.wgcsl import WGCSL

__all__ = ["WGCSL", "WGCSLPolicy"]
