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
def _inv3(M, n, out):
    """out[n] = M[n]^-1 of the 3x3 block M[n] (cofactors; indexed in place: a block's view
    costs more than its arithmetic in numba)."""
    a, b, c = M[n, 0, 0], M[n, 0, 1], M[n, 0, 2]
    d, e, f = M[n, 1, 0], M[n, 1, 1], M[n, 1, 2]
    g, h, k = M[n, 2, 0], M[n, 2, 1], M[n, 2, 2]
    c00, c01, c02 = e * k - f * h, f * g - d * k, d * h - e * g
    idet = 1.0 / (a * c00 + b * c01 + c * c02)
    out[n, 0, 0] = c00 * idet
    out[n, 1, 0] = c01 * idet
    out[n, 2, 0] = c02 * idet
    out[n, 0, 1] = (c * h - b * k) * idet
    out[n, 1, 1] = (a * k - c * g) * idet
    out[n, 2, 1] = (b * g - a * h) * idet
    out[n, 0, 2] = (b * f - c * e) * idet
    out[n, 1, 2] = (c * d - a * f) * idet
    out[n, 2, 2] = (a * e - b * d) * idet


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
    _inv3(A, 0, Dinv)
    for n in range(1, N):
        m = n - 1
        if (B[m, 0, 0] != 0.0 or B[m, 1, 1] != 0.0 or B[m, 2, 2] != 0.0 or B[m, 0, 1] != 0.0
                or B[m, 0, 2] != 0.0 or B[m, 1, 2] != 0.0 or B[m, 1, 0] != 0.0
                or B[m, 2, 0] != 0.0 or B[m, 2, 1] != 0.0):
            for i in range(3):
                for j in range(3):
                    W[n, i, j] = (B[m, i, 0] * Dinv[m, 0, j] + B[m, i, 1] * Dinv[m, 1, j]
                                  + B[m, i, 2] * Dinv[m, 2, j])
            for i in range(3):
                for j in range(3):
                    A[n, i, j] -= (W[n, i, 0] * B[m, 0, j] + W[n, i, 1] * B[m, 1, j]
                                   + W[n, i, 2] * B[m, 2, j])
                y[n, i] -= W[n, i, 0] * y[m, 0] + W[n, i, 1] * y[m, 1] + W[n, i, 2] * y[m, 2]
        _inv3(A, n, Dinv)
    for n in range(N - 1, -1, -1):
        z0, z1, z2 = y[n, 0], y[n, 1], y[n, 2]
        if n < N - 1:
            x0, x1, x2 = x[n + 1, 0], x[n + 1, 1], x[n + 1, 2]
            z0 -= B[n, 0, 0] * x0 + B[n, 0, 1] * x1 + B[n, 0, 2] * x2
            z1 -= B[n, 1, 0] * x0 + B[n, 1, 1] * x1 + B[n, 1, 2] * x2
            z2 -= B[n, 2, 0] * x0 + B[n, 2, 1] * x1 + B[n, 2, 2] * x2
        for i in range(3):
            x[n, i] = Dinv[n, i, 0] * z0 + Dinv[n, i, 1] * z1 + Dinv[n, i, 2] * z2
