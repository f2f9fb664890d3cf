#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""An independent checker of exported certificates (certificate 1), written from the inequalities
of modules/fisheyetri/include/opencv2/fisheyetri/certificate.hpp alone: no library code, the
standard library only, exact rational arithmetic (fractions) on the certificate's doubles.

    L_ii = (1 + mu_i) I_3,  L_ij = -l_ij [d_ij]_x,  d_ij = c_j - c_i
    Lag(u) = sum_i ||u_i - w_i||^2 / 2 + sum_i (mu_i / 2)(||u_i||^2 - 1) + sum_{i<j} l_ij det[u_i, u_j, d_ij]
    r = L u* - w,  B = (Lag(u*) - ||r||^2 / (2 tau)) / n
    valid iff (C1) tau > 0 and L - tau I is positive definite and (C2) lowerBound <= B.

u*_i is the double nearest (x - c_i) / ||x - c_i|| as computed here (any u* is allowed). (C1) is
decided by an exact LDL^T: every pivot > 0.

Usage: certificate_checker.py FILE.json, FILE holding {"certificates": [{...}, ...]} with the
fields kind, centers (n x 3), bearings (n x 3), point (3), mu (n), l (n x n), tau, lowerBound
(floats as JSON numbers, printed with 17 significant digits). Prints one line per certificate,
"accept" or "reject <reason>", in order.
"""
import json
import math
import sys
from fractions import Fraction as Q


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def positive_definite(M):
    """Exact LDL^T (Gaussian elimination without pivoting on a symmetric matrix): all pivots > 0."""
    A = [row[:] for row in M]
    m = len(A)
    for k in range(m):
        p = A[k][k]
        if p <= 0:
            return False
        for i in range(k + 1, m):
            if A[i][k] == 0:
                continue
            f = A[i][k] / p
            row_k, row_i = A[k], A[i]
            for j in range(k + 1, m):
                if row_k[j] != 0:
                    row_i[j] -= f * row_k[j]
    return True


def check(c):
    if c.get("kind") != 1:
        return "reject kind"
    n = len(c["centers"])
    if n < 2 or len(c["bearings"]) != n or len(c["mu"]) != n or len(c["l"]) != n:
        return "reject shape"
    C = [[Q(v) for v in row] for row in c["centers"]]
    W = [[Q(v) for v in row] for row in c["bearings"]]
    mu = [Q(v) for v in c["mu"]]
    l = [[Q(v) for v in row] for row in c["l"]]
    tau, lower = Q(c["tau"]), Q(c["lowerBound"])
    for i in range(n):
        if l[i][i] != 0 or any(l[i][j] != l[j][i] for j in range(n)):
            return "reject l not symmetric with zero diagonal"
    if tau <= 0:
        return "reject tau <= 0"
    # L - tau I, 3n x 3n.
    m = 3 * n
    M = [[Q(0)] * m for _ in range(m)]
    for i in range(n):
        for k in range(3):
            M[3 * i + k][3 * i + k] = 1 + mu[i] - tau
        for j in range(n):
            if i == j:
                continue
            d = [C[j][k] - C[i][k] for k in range(3)]
            # -l [d]_x, [d]_x = [[0, -d3, d2], [d3, 0, -d1], [-d2, d1, 0]]
            X = [[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]]
            for a in range(3):
                for b in range(3):
                    M[3 * i + a][3 * j + b] = -l[i][j] * X[a][b]
    if not positive_definite(M):
        return "reject L - tau I not positive definite"
    # u*: the doubles nearest the unit vectors (x - c_i) / ||x - c_i||.
    x = [float(v) for v in c["point"]]
    U = []
    for i in range(n):
        d = [x[k] - float(c["centers"][i][k]) for k in range(3)]
        r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if not r > 0:
            return "reject point on a centre"
        U.append([Q(d[k] / r) for k in range(3)])
    lag = Q(0)
    for i in range(n):
        lag += sum((U[i][k] - W[i][k]) ** 2 for k in range(3)) / 2
        lag += mu[i] / 2 * (dot(U[i], U[i]) - 1)
        for j in range(i + 1, n):
            d = [C[j][k] - C[i][k] for k in range(3)]
            lag += l[i][j] * dot(U[i], cross(U[j], d))  # det[u_i, u_j, d] = u_i . (u_j x d)
    # r = L u* - w.
    r2 = Q(0)
    for i in range(n):
        for a in range(3):
            v = (1 + mu[i]) * U[i][a] - W[i][a]
            for j in range(n):
                if j == i:
                    continue
                v += sum(M[3 * i + a][3 * j + b] * U[j][b] for b in range(3))
            r2 += v * v
    B = (lag - r2 / (2 * tau)) / n
    if not lower <= B:
        return "reject lowerBound %.17g above the proven %.17g" % (float(lower), float(B))
    return "accept"


def main():
    with open(sys.argv[1]) as f:
        data = json.load(f)
    for c in data["certificates"]:
        try:
            print(check(c))
        except (KeyError, TypeError, ValueError, ZeroDivisionError) as e:
            print("reject malformed: %s" % e)


if __name__ == "__main__":
    main()
