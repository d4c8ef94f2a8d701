#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Cross-check of the v1-ultimate-bound preset (README, "v1-decrease"): the volume fraction of
the (k, l, r) box below r*(k, l), the far end of the set where sup_{|d|<=D} V1' >= 0, from the
derivation of tests/certify/v1_decrease_test.cc (analytic_radius), independent of the search.

For x2 = xi >= 0, sup_{|d|<=D} V1' = max over s = +-1 of l*(-q^2 + s*D*q) + s*D*k*xi
- k*n*xi*atan(l*xi), q = m*atan(k*x1 + l*xi) + n*atan(l*xi): >= 0 exactly on the q-interval
between the roots of a quadratic, and x1 is increasing in q. The midpoint rule on N x N cells;
the grid in xi makes each r* slightly low. Usage: scripts/v1-volume-under-rstar.py [N]
"""
import math
import sys

M, N_GAIN, D = 5.0, 0.5, 0.25  # Table 1 x: m, n; D [m/s^2]
K_RANGE, L_RANGE, R_RANGE = (1.5, 3.5), (5.0, 10.0), (0.25, 2.0)  # the preset's box


def r_star(k, l, lines=1500, xi_max=2.5):
    best = 0.0
    for i in range(lines + 1):
        xi = xi_max * i / lines
        aw = math.atan(l * xi)
        for s in (1.0, -1.0):
            disc = D * D / 4 + (s * D * k * xi - k * N_GAIN * xi * aw) / l
            if disc < 0:
                continue
            for q in (s * D / 2 - math.sqrt(disc), s * D / 2 + math.sqrt(disc)):
                x1 = (math.tan((q - N_GAIN * aw) / M) - l * xi) / k
                best = max(best, abs(x1), xi)
    return best


def main():
    cells = int(sys.argv[1]) if len(sys.argv) > 1 else 64
    total = 0.0
    for i in range(cells):
        for j in range(cells):
            k = K_RANGE[0] + (K_RANGE[1] - K_RANGE[0]) * (i + 0.5) / cells
            l = L_RANGE[0] + (L_RANGE[1] - L_RANGE[0]) * (j + 0.5) / cells
            r = min(max(r_star(k, l), R_RANGE[0]), R_RANGE[1])
            total += (r - R_RANGE[0]) / (R_RANGE[1] - R_RANGE[0])
    print("volume below r*(k, l): %.2f %% (%d x %d cells)" % (100 * total / cells**2, cells, cells))


if __name__ == "__main__":
    main()
