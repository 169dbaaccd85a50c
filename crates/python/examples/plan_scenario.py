"""Plan a shipped scenario among obstacles (a TOML file, or a dict of the
same content). Run: python crates/python/examples/plan_scenario.py"""

import pathlib

import hitch

scenario = pathlib.Path(__file__).resolve().parents[3] / "scenarios" / "parallel_parking.toml"
plan = hitch.plan(scenario, seed=0)
poses = plan.sample(step=0.05)  # (N, 3): x, y, theta every 5 cm
print(plan)
print(f"{plan.cost:.3f} m, {plan.cusps} cusps, clearance >= {plan.clearance[1]:.3f} m, {len(poses)} poses")
