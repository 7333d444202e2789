"""The tape model of De & Ananthakrishna (PRE 2005), Eqs. (4)-(6), (8) and the peel force
(9) (numbered as in the paper; see docs/model.md), for the Python peers: a pure-Python
right-hand side and Jacobian (``math`` on floats, what a physicist would write for
``solve_ivp``) and numba-compiled versions of the same code
(``njit`` functions for SciPy, a ``cfunc`` for numbalsoda).

State y = (alpha, omega, u, v). With c = cos(theta), D = 1 - c, adot = omega - v/R,
G = l cos(alpha) - R c^2, L = sqrt(l^2 - 2 l R cos(alpha) + R^2), c = -l sin(alpha)/L:

    alpha' = adot
    omega' = (R/I) c/D f(v,V)
    u'     = V - v - R c adot
    v'     = [k u/m - f/(m D) - (R c)^2 f/(I D) + (R/L) adot^2 G] / D
    f(v,V) = 402 v^0.34 + 171 v^0.16 + 68 exp(v/7.7) - 2 V^1.5 - (415 - 45 V^0.4 - 0.35 V^2.15) v^0.5

Outside the domain (v <= 0) every function returns NaN, which the solvers treat as a failed
Newton iteration / rejected step (peel answers OutOfDomain there).

Jacobian: dc/dalpha = -G/L (from dL/dalpha = -R c), dG/dalpha = -l sin(alpha) - 2 R c dc/dalpha,
d(G/L)/dalpha = G'/L + G R c/L^2; written out in ``jac`` below.
"""

import math

import numpy as np

NAN = float("nan")


def make_python(I, m, V, k, R, l):
    """Pure-Python rhs(t, y) -> list and jac(t, y) -> list of lists, plus the 8-variable
    state+tangent versions rhs8/jac8 (tangent w' = J(x) w; the Newton matrix's coupling block
    d(J w)/dx by a forward difference of J)."""
    sqrt_coeff = 415.0 - 45.0 * V ** 0.4 - 0.35 * V ** 2.15
    offset = 2.0 * V ** 1.5
    sin, cos, sqrt, exp = math.sin, math.cos, math.sqrt, math.exp

    def rhs(t, y):
        alpha, omega, u, v = y[0], y[1], y[2], y[3]
        if not v > 0.0:
            return [NAN, NAN, NAN, NAN]
        f = 402.0 * v ** 0.34 + 171.0 * v ** 0.16 + 68.0 * exp(v / 7.7) - offset - sqrt_coeff * sqrt(v)
        sa, ca = sin(alpha), cos(alpha)
        L = sqrt(l * l - 2.0 * l * R * ca + R * R)
        c = -l * sa / L
        d = 1.0 - c
        adot = omega - v / R
        return [
            adot,
            R / I * c / d * f,
            V - v - R * c * adot,
            (k * u / m - f / (m * d) - (R * c) ** 2 * f / (I * d) + R / L * adot * adot * (l * ca - R * c * c)) / d,
        ]

    def jac(t, y):
        alpha, omega, u, v = y[0], y[1], y[2], y[3]
        if not v > 0.0:
            return [[NAN] * 4 for _ in range(4)]
        p34, p16, s, e = v ** 0.34, v ** 0.16, sqrt(v), exp(v / 7.7)
        f = 402.0 * p34 + 171.0 * p16 + 68.0 * e - offset - sqrt_coeff * s
        df = 402.0 * 0.34 * p34 / v + 171.0 * 0.16 * p16 / v + 68.0 / 7.7 * e - 0.5 * sqrt_coeff / s
        sa, ca = sin(alpha), cos(alpha)
        L = sqrt(l * l - 2.0 * l * R * ca + R * R)
        c = -l * sa / L
        d = 1.0 - c
        adot = omega - v / R
        g = l * ca - R * c * c
        dc = -g / L
        dg = -l * sa - 2.0 * R * c * dc
        dgl = dg / L + g * R * c / (L * L)
        a = 1.0 / m + R * R * c * c / I
        bracket = k * u / m - f * a / d + R / L * adot * adot * g
        da_d = 2.0 * R * R * c * dc / (I * d) + a * dc / (d * d)
        db = -f * da_d + R * adot * adot * dgl
        return [
            [0.0, 1.0, 0.0, -1.0 / R],
            [R / I * f * dc / (d * d), 0.0, 0.0, R / I * c / d * df],
            [-R * dc * adot, -R * c, 0.0, -1.0 + c],
            [db / d + bracket * dc / (d * d), 2.0 * R / L * adot * g / d, k / (m * d), (-df * a / d - 2.0 * adot * g / L) / d],
        ]

    def rhs8(t, z):
        x = z[:4]
        dx = rhs(t, x)
        J = jac(t, x)
        w0, w1, w2, w3 = z[4], z[5], z[6], z[7]
        return dx + [r[0] * w0 + r[1] * w1 + r[2] * w2 + r[3] * w3 for r in J]

    def jac8(t, z):
        x = [z[0], z[1], z[2], z[3]]
        w = z[4:]
        J = jac(t, x)
        Jw = [sum(J[i][j] * w[j] for j in range(4)) for i in range(4)]
        out = [[0.0] * 8 for _ in range(8)]
        for i in range(4):
            for j in range(4):
                out[i][j] = J[i][j]
                out[4 + i][4 + j] = J[i][j]
        for j in range(4):
            h = 1.5e-8 * max(1.0, abs(x[j]))
            xp = list(x)
            xp[j] += h
            Jp = jac(t, xp)
            for i in range(4):
                out[4 + i][j] = (sum(Jp[i][q] * w[q] for q in range(4)) - Jw[i]) / h
        return out

    return rhs, jac, rhs8, jac8


def params_array(I, m, V, k, R, l):
    """The parameter vector of the numba functions: (I, m, V, k, R, l, 415 - 45 V^0.4 -
    0.35 V^2.15, 2 V^1.5)."""
    return np.array([I, m, V, k, R, l, 415.0 - 45.0 * V ** 0.4 - 0.35 * V ** 2.15, 2.0 * V ** 1.5])


NP = 8  # length of params_array


def make_numba():
    """The same functions compiled by numba, parameters passed as ``p = params_array(...)`` so
    that one compilation serves every point: njit ``rhs_nb(t, y, p)`` / ``jac_nb(t, y, p)`` for
    SciPy (``args=(p,)``) and cfuncs for numbalsoda, whose ``data`` array is
    ``[nfev counter, p (8), scratch for J (16)]`` (rhs4: state only; rhs8: state + tangent).
    Returns (rhs_nb, jac_nb, rhs4 address, rhs8 address, rhs12 address): rhs12 carries two tangent
    columns."""
    import numba as nb
    from numbalsoda import lsoda_sig

    @nb.njit(cache=True)
    def rhs_core(y, dy, p):
        I, m, V, k, R, l, sqrt_coeff, offset = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
        alpha, omega, u, v = y[0], y[1], y[2], y[3]
        if not v > 0.0:
            for i in range(4):
                dy[i] = np.nan
            return
        f = 402.0 * v ** 0.34 + 171.0 * v ** 0.16 + 68.0 * math.exp(v / 7.7) - offset - sqrt_coeff * math.sqrt(v)
        sa, ca = math.sin(alpha), math.cos(alpha)
        L = math.sqrt(l * l - 2.0 * l * R * ca + R * R)
        c = -l * sa / L
        d = 1.0 - c
        adot = omega - v / R
        dy[0] = adot
        dy[1] = R / I * c / d * f
        dy[2] = V - v - R * c * adot
        dy[3] = (k * u / m - f / (m * d) - (R * c) ** 2 * f / (I * d) + R / L * adot * adot * (l * ca - R * c * c)) / d

    @nb.njit(cache=True)
    def jac_core(y, J, p):
        """J row-major into the flat length-16 array J."""
        I, m, V, k, R, l, sqrt_coeff, offset = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
        alpha, omega, u, v = y[0], y[1], y[2], y[3]
        if not v > 0.0:
            for i in range(16):
                J[i] = np.nan
            return
        p34, p16, s, e = v ** 0.34, v ** 0.16, math.sqrt(v), math.exp(v / 7.7)
        f = 402.0 * p34 + 171.0 * p16 + 68.0 * e - offset - sqrt_coeff * s
        df = 402.0 * 0.34 * p34 / v + 171.0 * 0.16 * p16 / v + 68.0 / 7.7 * e - 0.5 * sqrt_coeff / s
        sa, ca = math.sin(alpha), math.cos(alpha)
        L = math.sqrt(l * l - 2.0 * l * R * ca + R * R)
        c = -l * sa / L
        d = 1.0 - c
        adot = omega - v / R
        g = l * ca - R * c * c
        dc = -g / L
        dg = -l * sa - 2.0 * R * c * dc
        dgl = dg / L + g * R * c / (L * L)
        a = 1.0 / m + R * R * c * c / I
        bracket = k * u / m - f * a / d + R / L * adot * adot * g
        da_d = 2.0 * R * R * c * dc / (I * d) + a * dc / (d * d)
        db = -f * da_d + R * adot * adot * dgl
        J[0] = 0.0
        J[1] = 1.0
        J[2] = 0.0
        J[3] = -1.0 / R
        J[4] = R / I * f * dc / (d * d)
        J[5] = 0.0
        J[6] = 0.0
        J[7] = R / I * c / d * df
        J[8] = -R * dc * adot
        J[9] = -R * c
        J[10] = 0.0
        J[11] = -1.0 + c
        J[12] = db / d + bracket * dc / (d * d)
        J[13] = 2.0 * R / L * adot * g / d
        J[14] = k / (m * d)
        J[15] = (-df * a / d - 2.0 * adot * g / L) / d

    @nb.njit(cache=True)
    def rhs_nb(t, y, p):
        dy = np.empty(4)
        rhs_core(y, dy, p)
        return dy

    @nb.njit(cache=True)
    def jac_nb(t, y, p):
        J = np.empty(16)
        jac_core(y, J, p)
        return J.reshape((4, 4))

    @nb.cfunc(lsoda_sig, cache=True)
    def rhs4_c(t, y_, dy_, data_):
        y = nb.carray(y_, (4,))
        dy = nb.carray(dy_, (4,))
        data = nb.carray(data_, (1 + NP + 16,))
        data[0] += 1.0
        rhs_core(y, dy, data[1:1 + NP])

    @nb.cfunc(lsoda_sig, cache=True)
    def rhs8_c(t, z_, dz_, data_):
        z = nb.carray(z_, (8,))
        dz = nb.carray(dz_, (8,))
        data = nb.carray(data_, (1 + NP + 16,))
        data[0] += 1.0
        p = data[1:1 + NP]
        rhs_core(z[:4], dz[:4], p)
        J = data[1 + NP:]  # scratch: no allocation inside the cfunc
        jac_core(z[:4], J, p)
        for i in range(4):
            dz[4 + i] = J[4 * i] * z[4] + J[4 * i + 1] * z[5] + J[4 * i + 2] * z[6] + J[4 * i + 3] * z[7]

    @nb.cfunc(lsoda_sig, cache=True)
    def rhs12_c(t, z_, dz_, data_):
        z = nb.carray(z_, (12,))
        dz = nb.carray(dz_, (12,))
        data = nb.carray(data_, (1 + NP + 16,))
        data[0] += 1.0
        p = data[1:1 + NP]
        rhs_core(z[:4], dz[:4], p)
        J = data[1 + NP:]
        jac_core(z[:4], J, p)
        for c in range(2):
            o = 4 + 4 * c
            for i in range(4):
                dz[o + i] = J[4 * i] * z[o] + J[4 * i + 1] * z[o + 1] + J[4 * i + 2] * z[o + 2] + J[4 * i + 3] * z[o + 3]

    return rhs_nb, jac_nb, rhs4_c.address, rhs8_c.address, rhs12_c.address


def numbalsoda_data(p):
    """The ``data`` array of the cfuncs for parameters ``p``."""
    d = np.zeros(1 + NP + 16)
    d[1:1 + NP] = p
    return d
