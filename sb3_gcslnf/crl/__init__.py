from sb3_gcslnf.crl.crl import ContrastiveRL
from sb3_gcslnf.crl.policies import ContinuousContrastivePolicy, DiscreteContrastivePolicy, MultiInputPolicy

__all__ = ["ContinuousContrastivePolicy", "ContrastiveRL", "DiscreteContrastivePolicy", "MultiInputPolicy"]
