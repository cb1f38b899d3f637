"""``reproduction/benchmarks/speed.py`` judges each speed target from its figures, pass or fail."""

from __future__ import annotations

from reproduction.tests.benchmark_scripts import load_benchmark


def figures(sampler_1e6: float, step: float) -> dict:
    runs = [{"env_id": env_id, "algo": algo, "seconds": seconds, "reached": True}
            for env_id in ("sb3_gcslnf/PointMass-v0", "sb3_gcslnf/FourRoom-v0")
            for algo, seconds in (("gcslnf", 10.0), ("her_dqn", 20.0))]  # fmt: skip
    return {"sampler_ms": {"1e4": 0.200, "1e6": sampler_1e6}, "gather_floor_ms": {"1e4": 0.100, "1e6": 0.190},
            "gradient_step_ms": step, "torch_floor_ms": 10.0, "time_to_target": runs}  # fmt: skip


def test_the_sampler_may_grow_by_its_gather_floors_growth_plus_25_microseconds():
    speed = load_benchmark("speed")
    judged = {name: passed for name, _, passed in speed.targets(figures(0.314, 12.0))}  # 114 µs = 90 + 24
    assert all(judged.values()) and len(judged) == 4
    failed = {name for name, _, passed in speed.targets(figures(0.316, 13.5)) if not passed}
    assert failed == {
        "sampler growth 1e4 -> 1e6 <= gather floor's growth + 25 µs",
        "gradient step <= 1.3x its pure-torch floor",
    }
