from sb3_gcslnf.her_a2c.her_a2c import HerA2C
from sb3_gcslnf.her_a2c.policies import HerA2CPolicy, MultiInputPolicy

__all__ = ["HerA2C", "HerA2CPolicy", "MultiInputPolicy"]
