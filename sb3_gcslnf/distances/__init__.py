"""Distances over the goal space that give GCSL-NF its L_o targets (paper section 3.3 and Table 2).

``DISTANCES`` names each one; ``GCSLNF(distance_class=...)`` takes a class or one of these names.
"""

from sb3_gcslnf.distances.base import GoalDistance
from sb3_gcslnf.distances.learned import LearnedDistance
from sb3_gcslnf.distances.simclr_tt import SimCLRTTDistance
from sb3_gcslnf.distances.successor import SuccessorDistance

#: name -> distance class, the names ``GCSLNF(distance_class=...)`` takes
DISTANCES: dict[str, type[GoalDistance]] = {
    "learned": LearnedDistance,  # p_phi, section 3.3 (the default)
    "simclr_tt": SimCLRTTDistance,  # section 6.2, eq. 12
    "successor": SuccessorDistance,  # section 6.2, eq. 13
}


def distance_class_of(distance: str | type[GoalDistance]) -> type[GoalDistance]:
    """The class of a registered distance name, or ``distance`` itself when it is a ``GoalDistance`` class."""
    if isinstance(distance, str):
        if distance not in DISTANCES:
            raise ValueError(f"unknown distance {distance!r}; registered: {', '.join(DISTANCES)}")
        return DISTANCES[distance]
    if not (isinstance(distance, type) and issubclass(distance, GoalDistance)):
        raise ValueError(f"distance_class must be a GoalDistance subclass or one of {list(DISTANCES)}, got {distance!r}")
    return distance


__all__ = ["DISTANCES", "GoalDistance", "LearnedDistance", "SimCLRTTDistance", "SuccessorDistance", "distance_class_of"]
