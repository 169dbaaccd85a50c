"""Plot a Reeds–Shepp path with matplotlib (optional: pip install matplotlib).

Run: python crates/python/examples/reeds_shepp_plot.py [out.png]
"""

import math
import sys

import hitch

path = hitch.reeds_shepp((0, 0, 0), (-1, 2, math.pi / 3), radius=1.0)
xy = path.sample(0.02)
print(path.word, path.length, path.cusps)

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)  # matplotlib is optional
plt.plot(xy[:, 0], xy[:, 1])
plt.axis("equal")
plt.title(f"{path.word}: length {path.length:.3f}")
plt.savefig(sys.argv[1] if len(sys.argv) > 1 else "reeds_shepp.png")
