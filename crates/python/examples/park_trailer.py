"""Park a robot with a trailer (no obstacles): exact steering, the trailer
angle phi included in the goal. Run: python crates/python/examples/park_trailer.py"""

import math

import hitch

plan = hitch.trailer.park((0, 0, 0, math.pi / 3), (-1, 1, math.pi / 2, 0), lr=1.0, lt=4.0)
samples = plan.sample(dt=1e-3)  # t, u1, u2 and the path (t, x, y, theta, phi)
print(plan)
print(f"cost {plan.cost:.4f}, cusps {plan.cusps}, end error {plan.error:.1e}, {len(samples)} samples")
