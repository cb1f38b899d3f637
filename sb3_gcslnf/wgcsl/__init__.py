from sb3_gcslnf.wgcsl.policies import MultiInputPolicy, WGCSLPolicy
from sb3_gcslnf.wgcsl.wgcsl import WGCSL

__all__ = ["WGCSL", "MultiInputPolicy", "WGCSLPolicy"]
