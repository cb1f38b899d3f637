from sb3_gcslnf.gcslnf.gcslnf import GCSLNF
from sb3_gcslnf.gcslnf.policies import ContinuousGCSLNFPolicy, DiscreteGCSLNFPolicy, MultiInputPolicy

__all__ = ["GCSLNF", "ContinuousGCSLNFPolicy", "DiscreteGCSLNFPolicy", "MultiInputPolicy"]
