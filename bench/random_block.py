#!/usr/bin/env python3
# The block of issue 9, sampled at random: 40 x 30 x 20 mm (base z 0..8 over the whole
# footprint, a step z 8..20 over the back half y 15..30), a through-hole of radius 6 mm
# at (20, 7.5) through the base, every visible face sampled uniformly at 60 points per
# mm² (a face chosen in proportion to its area, the hole cut out by rejection), Gaussian
# noise of σ 0.01 mm on x, y and z. Units mm. Deterministic (seed 7).
#   bench/random_block.py OUT.xyz     (294,923 points; then, as the issue asks:
#   cloudrp slice OUT.xyz -o block.cli --tol 0.1 --min-layer 0.05)
# The ideal stack is 2 layers (z 0..8 with the hole, 8..20 the back half): its spacing
# (0.063 mm median) is close to ε, which is what makes it hard (docs/results/two-sided.md).
import bisect
import math
import random
import sys

random.seed(7)
R, HX, HY = 6.0, 20.0, 7.5
# (axis of the normal, its coordinate, (lo a0, lo a1), (hi a0, hi a1), hole cut out)
rects = [(2, 0, (0, 0), (40, 30), True), (2, 8, (0, 0), (40, 15), True), (2, 20, (0, 15), (40, 30), False),
         (1, 0, (0, 0), (40, 8), False), (1, 30, (0, 0), (40, 20), False), (1, 15, (0, 8), (40, 20), False),
         (0, 0, (0, 0), (30, 8), False), (0, 0, (15, 8), (30, 20), False), (0, 40, (0, 0), (30, 8), False),
         (0, 40, (15, 8), (30, 20), False)]
areas = [(r[3][0] - r[2][0]) * (r[3][1] - r[2][1]) - (math.pi * R * R if r[4] else 0) for r in rects]
areas.append(2 * math.pi * R * 8)  # the hole's wall
total = sum(areas)
n = int(60 * total)
cum, s = [], 0.0
for a in areas:
    s += a
    cum.append(s)
out = []
for _ in range(n):
    f = bisect.bisect(cum, random.random() * total)
    if f == len(rects):
        t = 2 * math.pi * random.random()
        q = [HX + R * math.cos(t), HY + R * math.sin(t), 8 * random.random()]
    else:
        ax, fx, lo, hi, hole = rects[f]
        a0 = 1 if ax == 0 else 0
        a1 = 1 if ax == 2 else 2
        while True:
            q = [0.0, 0.0, 0.0]
            q[ax] = fx
            q[a0] = random.uniform(lo[0], hi[0])
            q[a1] = random.uniform(lo[1], hi[1])
            if not hole or (q[0] - HX) ** 2 + (q[1] - HY) ** 2 >= R * R:
                break
    out.append("%.5f %.5f %.5f" % tuple(c + random.gauss(0, 0.01) for c in q))
with open(sys.argv[1], "w") as fh:
    fh.write("\n".join(out) + "\n")
print(n)
