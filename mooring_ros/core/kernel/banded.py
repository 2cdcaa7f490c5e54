"""A symmetric block-tridiagonal solve with 3x3 blocks, compiled: the implicit scheme's system
(:mod:`.implicit`) along the lines' nodes, O(N) in time and memory.

The matrix has the diagonal blocks ``A[n]`` and the symmetric coupling blocks ``B[n]`` between
node n and node n + 1 (a zero block where no segment joins them: between two lines, or at a
prescribed node, whose row is the identity). It is symmetric positive definite (a mass matrix
plus positive stiffness and damping), so the block Thomas algorithm (block LU without pivoting)
is stable.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, error_model="numpy")
def _inv3(M, out):
    """out = M^-1 of the 3x3 block M (cofactors)."""
    a, b, c = M[0, 0], M[0, 1], M[0, 2]
    d, e, f = M[1, 0], M[1, 1], M[1, 2]
    g, h, k = M[2, 0], M[2, 1], M[2, 2]
    c00, c01, c02 = e * k - f * h, f * g - d * k, d * h - e * g
    idet = 1.0 / (a * c00 + b * c01 + c * c02)
    out[0, 0] = c00 * idet
    out[1, 0] = c01 * idet
    out[2, 0] = c02 * idet
    out[0, 1] = (c * h - b * k) * idet
    out[1, 1] = (a * k - c * g) * idet
    out[2, 1] = (b * g - a * h) * idet
    out[0, 2] = (b * f - c * e) * idet
    out[1, 2] = (c * d - a * f) * idet
    out[2, 2] = (a * e - b * d) * idet


@njit(cache=True, error_model="numpy")
def block_tridiagonal_solve(A, B, y, x, Dinv, W):
    """x = T^-1 y for the symmetric block-tridiagonal T of diagonal blocks ``A`` (N, 3, 3) and
    coupling blocks ``B`` (N, 3, 3; B[n] joins n and n + 1, B[N-1] unused).

    Block Thomas: forward elimination D_0 = A_0, D_n = A_n - B_{n-1} D_{n-1}^-1 B_{n-1},
    z_n = y_n - B_{n-1} D_{n-1}^-1 z_{n-1}; back substitution
    x_n = D_n^-1 (z_n - B_n x_{n+1}). ``A`` and ``y`` are overwritten (D and z); ``Dinv`` and
    ``W`` (N, 3, 3) are scratch (D^-1 and B_{n-1} D_{n-1}^-1).
    """
    N = A.shape[0]
    _inv3(A[0], Dinv[0])
    for n in range(1, N):
        Bp, Dp, Wn = B[n - 1], Dinv[n - 1], W[n]
        nonzero = False
        for i in range(3):
            for j in range(3):
                if Bp[i, j] != 0.0:
                    nonzero = True
        if nonzero:
            for i in range(3):
                for j in range(3):
                    Wn[i, j] = Bp[i, 0] * Dp[0, j] + Bp[i, 1] * Dp[1, j] + Bp[i, 2] * Dp[2, j]
            for i in range(3):
                for j in range(3):
                    A[n, i, j] -= Wn[i, 0] * Bp[0, j] + Wn[i, 1] * Bp[1, j] + Wn[i, 2] * Bp[2, j]
                y[n, i] -= Wn[i, 0] * y[n - 1, 0] + Wn[i, 1] * y[n - 1, 1] + Wn[i, 2] * y[n - 1, 2]
        _inv3(A[n], Dinv[n])
    for n in range(N - 1, -1, -1):
        z0, z1, z2 = y[n, 0], y[n, 1], y[n, 2]
        if n < N - 1:
            Bn = B[n]
            z0 -= Bn[0, 0] * x[n + 1, 0] + Bn[0, 1] * x[n + 1, 1] + Bn[0, 2] * x[n + 1, 2]
            z1 -= Bn[1, 0] * x[n + 1, 0] + Bn[1, 1] * x[n + 1, 1] + Bn[1, 2] * x[n + 1, 2]
            z2 -= Bn[2, 0] * x[n + 1, 0] + Bn[2, 1] * x[n + 1, 1] + Bn[2, 2] * x[n + 1, 2]
        Di = Dinv[n]
        for i in range(3):
            x[n, i] = Di[i, 0] * z0 + Di[i, 1] * z1 + Di[i, 2] * z2
