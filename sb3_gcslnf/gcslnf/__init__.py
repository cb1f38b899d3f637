from sb3_gcslnf.gcslnf.gcslnf import GCSLNF

__all__ = ["GCSLNF"]
