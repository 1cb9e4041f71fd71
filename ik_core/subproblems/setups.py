"""
Random subproblems with known answers, in the manner of IK-Geo's ``setups.rs``.

Each ``*_setup(rng, n)`` builds ``n`` random problems from known angles
(so every returned answer can be checked against the angle that made
the problem); ``*_setup_ls`` builds infeasible ones (whose answer must be a
local minimum of the error); ``*_error`` measures how far given angles are
from solving a problem; :func:`is_at_local_min` checks a least-squares answer.
"""

from __future__ import annotations

import numpy as np

from ..geometry import rodrigues


def random_unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def rotate(k, theta, p):
    """R(k_i, θ_i) p_i row by row."""
    return np.einsum('nij,nj->ni', np.stack([rodrigues(ki, ti) for ki, ti in zip(k, theta)]), p)


# -- PK1
def pk1_setup(rng, n):
    k, p = random_unit(rng, n), rng.normal(size=(n, 3))
    theta = rng.uniform(-np.pi, np.pi, n)
    return {'k': k, 'p': p, 'q': rotate(k, theta, p), 'theta': theta}


def pk1_error(prob, theta):
    return np.linalg.norm(rotate(prob['k'], theta, prob['p']) - prob['q'], axis=1)


# -- PK2
def pk2_setup(rng, n):
    k1, k2, p = random_unit(rng, n), random_unit(rng, n), rng.normal(size=(n, 3))
    t1, t2 = rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)
    q = rotate(k1, t1, rotate(k2, t2, p))
    return {'k1': k1, 'k2': k2, 'p': p, 'q': q, 'theta1': t1, 'theta2': t2}


def pk2_setup_ls(rng, n):
    """
    Infeasible: |p| = |q| but no x has both k2ᵀx = k2ᵀp and k1ᵀx = k1ᵀq on the sphere.

    In PK2's terms, γ² < 0.
    """
    out = {key: [] for key in ('k1', 'k2', 'p', 'q')}
    while len(out['p']) < n:
        k1, k2 = random_unit(rng, 1)[0], random_unit(rng, 1)[0]
        p = rng.normal(size=3)
        q = random_unit(rng, 1)[0] * np.linalg.norm(p)
        b, s2 = k1 @ k2, np.sum(np.cross(k1, k2) ** 2)
        pu, qu = p / np.linalg.norm(p), q / np.linalg.norm(q)
        a_, b_ = (k1 @ qu - b * (k2 @ pu)) / s2, (k2 @ pu - b * (k1 @ qu)) / s2
        if 1.0 - a_**2 - b_**2 - 2 * a_ * b_ * b < -1e-3:
            for key, v in zip(('k1', 'k2', 'p', 'q'), (k1, k2, p, q)):
                out[key].append(v)
    return {key: np.array(v) for key, v in out.items()}


def pk2_error(prob, theta1, theta2):
    return np.linalg.norm(
        rotate(prob['k1'], theta1, rotate(prob['k2'], theta2, prob['p'])) - prob['q'], axis=1
    )


# -- PK3
def pk3_setup(rng, n):
    k, p, q = random_unit(rng, n), rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    theta = rng.uniform(-np.pi, np.pi, n)
    delta = np.linalg.norm(rotate(k, theta, p) - q, axis=1)
    return {'k': k, 'p': p, 'q': q, 'delta': delta, 'theta': theta}


def pk3_setup_tangent(rng, n):
    """δ equal to the largest or smallest distance the orbit reaches: one (double) solution."""
    prob = pk3_setup(rng, n)
    k, p, q = prob['k'], prob['p'], prob['q']
    c = np.sum(k * p, axis=1, keepdims=True) * k
    r = np.linalg.norm(p - c, axis=1)
    qc = q - c
    h = np.sum(k * qc, axis=1)
    d = np.linalg.norm(qc - h[:, None] * k, axis=1)
    far = rng.random(n) < 0.5
    prob['delta'] = np.sqrt(h**2 + np.where(far, (r + d) ** 2, (r - d) ** 2))
    prob['far'] = far
    return prob


def pk3_setup_ls(rng, n):
    prob = pk3_setup_tangent(rng, n)
    prob['delta'] = np.where(prob['far'], prob['delta'] * 1.5, prob['delta'] * 0.5)
    return prob


def pk3_error(prob, theta):
    dist = np.linalg.norm(rotate(prob['k'], theta, prob['p']) - prob['q'], axis=1)
    return np.abs(dist - prob['delta'])


# -- SP4
def sp4_setup(rng, n):
    h, k, p = random_unit(rng, n), random_unit(rng, n), rng.normal(size=(n, 3))
    theta = rng.uniform(-np.pi, np.pi, n)
    d = np.sum(h * rotate(k, theta, p), axis=1)
    return {'h': h, 'k': k, 'p': p, 'd': d, 'theta': theta}


def sp4_setup_ls(rng, n):
    prob = sp4_setup(rng, n)
    reach = np.linalg.norm(prob['p'], axis=1)
    prob['d'] = np.sign(rng.normal(size=n)) * (reach * 1.5 + 0.1)
    return prob


def sp4_error(prob, theta):
    return np.abs(np.sum(prob['h'] * rotate(prob['k'], theta, prob['p']), axis=1) - prob['d'])


def is_at_local_min(error_fn, theta, eps=1e-5):
    """Return True where the error at θ is no larger than at θ ± eps (a least-squares answer)."""
    e0 = error_fn(theta)
    return (e0 <= error_fn(theta + eps) + 1e-12) & (e0 <= error_fn(theta - eps) + 1e-12)


# -- SP6
def sp6_setup(rng, n):
    """Random h1..h4, k1, k2, p1..p4 and known (θ1, θ2); d1, d2 from them."""
    prob = {f'h{i}': random_unit(rng, n) for i in range(1, 5)}
    prob.update(
        k1=random_unit(rng, n),
        k2=random_unit(rng, n),
        **{f'p{i}': rng.normal(size=(n, 3)) for i in range(1, 5)},
    )
    prob['theta1'], prob['theta2'] = rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)
    prob['d1'], prob['d2'] = sp6_lhs(prob, prob['theta1'], prob['theta2'])
    return prob


def sp6_lhs(prob, theta1, theta2):
    """Return the two left-hand sides of SP6 at (θ1, θ2)."""

    def term(h, k, p, t):
        return np.sum(prob[h] * rotate(prob[k], t, prob[p]), axis=1)

    return (
        term('h1', 'k1', 'p1', theta1) + term('h2', 'k2', 'p2', theta2),
        term('h3', 'k1', 'p3', theta1) + term('h4', 'k2', 'p4', theta2),
    )


def sp6_setup_ls(rng, n):
    """Infeasible: d1 beyond what the first equation's two terms can reach together."""
    prob = sp6_setup(rng, n)
    reach = np.linalg.norm(prob['p1'], axis=1) + np.linalg.norm(prob['p2'], axis=1)
    prob['d1'] = np.sign(rng.normal(size=n)) * (1.5 * reach + 0.1)
    return prob


def sp6_error(prob, theta1, theta2):
    """Largest absolute residual of the two equations."""
    l1, l2 = sp6_lhs(prob, theta1, theta2)
    return np.maximum(np.abs(l1 - prob['d1']), np.abs(l2 - prob['d2']))
