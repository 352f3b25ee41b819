"""Adaptive particle swarm of seed 000 (Xiang, Gu and Ge), and its use on the MZC objective."""

from __future__ import annotations

import numpy as np

from ._circle import CircleProblem
from ._common import check_positive_int, check_real, resolve_rng

__all__ = ["pso_circle", "adaptive_pso", "PSO_DEFAULTS"]

#: the published PSO parameters (seed 000 sections III.B-E and IV)
PSO_DEFAULTS = dict(n_particles=40, generations=280, c1=2.0, c2=2.0, w_ini=1.1, w_e=0.5,
                    w_s=0.04, eps1=1e-8, eps2=1e-8, k_mut=0.1, sigma_d=0.08, f_d=0.06)


def check_pso_options(opts: dict) -> dict:
    out = dict(opts)
    out["n_particles"] = check_positive_int("n_particles", opts["n_particles"], 2)
    out["generations"] = check_positive_int("generations", opts["generations"], 0)
    for name in ("c1", "c2", "w_ini", "w_e", "w_s", "sigma_d", "f_d"):
        out[name] = check_real(name, opts[name], low=0, low_open=False)
    for name in ("eps1", "eps2"):
        out[name] = check_real(name, opts[name], low=0)
    out["k_mut"] = check_real("k_mut", opts["k_mut"], low=0, high=1, low_open=False,
                              high_open=False)
    return out


def adaptive_pso(F, dim, gen, *, n_particles, generations, c1, c2, w_ini, w_e, w_s, eps1,
                 eps2, k_mut, sigma_d, f_d, lower=-1.0, upper=1.0, project=None,
                 local=None, local_cost=0, record=None, progress=None):
    """Minimise ``F`` (vectorised over rows) with the adaptive PSO of seed 000.

    Velocity and position updates (eqs. 9-10) with ``c1 = c2 = 2`` and uniform ``r1, r2``;
    inertia ``w = w_ini - w_e e - w_s sigma`` (eq. 13) from the evolution-speed factor
    ``e = (F(gbest_t) + eps1) / (F(gbest_{t-1}) + eps1)`` (eq. 11) and the aggregation
    degree ``sigma`` (eq. 12, normalised spread of the particles' objective values, with
    ``eps2``); mutation probability ``p_m = k_mut`` when ``sigma < sigma_d`` and
    ``F(gbest) > f_d``, else 0 (eq. 14); each velocity element is then multiplied by
    ``1 + r`` (eq. 15) and each position element moved towards a bound (eq. 16), each
    with probability ``p_m``.

    Unpublished details, chosen here: velocities start uniform in ``+-(upper - lower)/2``
    and are clamped to ``+-(upper - lower)``; positions are clipped to the search box
    (the paper only says the search space is ``(-1, 1)``); the first move uses
    ``e = 0``.  ``project`` (e.g. the unit-norm rule, eq. 8) is applied after every move,
    ``local`` (e.g. 10 BP steps) after that, before evaluation (Lamarckian hybrid).

    Returns ``(gbest, F(gbest), history, evaluations, trace)`` where ``history`` has the
    best objective after each generation (index 0: the initial swarm) and ``trace`` a
    dict: ``"steps"`` the (inertia, sigma, mutation probability) of every generation,
    ``"record"`` the values of ``record(gbest)`` after each generation when given.
    ``progress(g, generations)``, when given, is called after generation ``g = 1, ...``.
    """
    span = upper - lower
    vmax = span
    x = gen.uniform(lower, upper, size=(n_particles, dim))
    v = gen.uniform(-span / 2, span / 2, size=(n_particles, dim))
    if project is not None:
        x = project(x)
    if local is not None:
        x = local(x)
    f = F(x)
    evaluations = n_particles * (1 + local_cost)
    pbest, pf = x.copy(), f.copy()
    g = int(np.argmin(pf))
    gbest, gf = pbest[g].copy(), float(pf[g])
    history = [gf]
    steps = []
    recorded = [] if record is None else [record(gbest)]
    e = 0.0
    sigma = _aggregation(f, eps2)
    w = w_ini - w_e * e - w_s * sigma
    for _ in range(generations):
        r1 = gen.random((n_particles, dim))
        r2 = gen.random((n_particles, dim))
        v = w * v + c1 * r1 * (pbest - x) + c2 * r2 * (gbest - x)
        np.clip(v, -vmax, vmax, out=v)
        x = x + v
        pm = k_mut if (sigma < sigma_d and gf > f_d) else 0.0
        if pm > 0:
            mv = gen.random(v.shape) < pm
            v[mv] *= 1.0 + gen.random(int(mv.sum()))
            mx = gen.random(x.shape) < pm
            r = gen.random(int(mx.sum()))
            xm = x[mx]
            x[mx] = np.where(r < 0.5, xm + r * (upper - xm), xm - r * (xm - lower))
        np.clip(x, lower, upper, out=x)
        if project is not None:
            x = project(x)
        if local is not None:
            x = local(x)
        f = F(x)
        evaluations += n_particles * (1 + local_cost)
        better = f < pf
        pbest[better] = x[better]
        pf[better] = f[better]
        g = int(np.argmin(pf))
        gf_prev = gf
        if pf[g] < gf:
            gbest, gf = pbest[g].copy(), float(pf[g])
        e = (gf + eps1) / (gf_prev + eps1)
        sigma = _aggregation(f, eps2)
        steps.append((w, sigma, pm))
        w = w_ini - w_e * e - w_s * sigma
        history.append(gf)
        if record is not None:
            recorded.append(record(gbest))
        if progress is not None:
            progress(len(history) - 1, generations)
    return gbest, gf, history, evaluations, {"steps": steps, "record": recorded}


def _aggregation(f: np.ndarray, eps2: float) -> float:
    """Seed 000 eq. (12): RMS of ``(F_i - F_T) / max(F_g - F_T + eps2, F_T - F_b + eps2)``."""
    ft = float(np.mean(f))
    den = max(float(np.max(f)) - ft + eps2, ft - float(np.min(f)) + eps2)
    return float(np.sqrt(np.mean(((f - ft) / den) ** 2)))


def pso_circle(points, *, seed=None, rng=None, k: float | None = None, start=None,
               progress=None, **options):
    """Minimum-zone circularity by the adaptive PSO of seed 000, in two dimensions.

    The same optimiser as :func:`bp_pso_ellipse` (40 particles, 280 generations,
    ``c1 = c2 = 2``, ``w = w_ini - w_e e - w_s sigma`` with 1.1, 0.5, 0.04, mutation
    ``k_mut = 0.1`` when ``sigma < 0.08`` and ``F(gbest) > 0.06``; see
    :func:`adaptive_pso`) on the objective of seed 002: the zone width
    ``max r - min r`` at the centre.  As in the GA, a particle is the centre offset from
    the least-squares centre; the published search space ``(-1, 1)^2`` is mapped onto
    ``(-k, k)^2`` (default ``k`` = the LS zone width, as for :func:`ga_circle`) and ``F`` is
    the width in units of ``k``, so that the thresholds keep their published scale.

    Parameters
    ----------
    points : array_like, shape (n, 2)
    seed, rng
        As for :func:`ga_circle`.
    k : float, optional
        Half-width of the search box around the LS centre (data units).
    start : (float, float), optional
        Centre of the search box; default the least-squares centre.
    progress : callable, optional
        Called as ``progress(g, generations)`` after generation ``g = 1, ...``; it does
        not change the result.
    **options
        Any of ``n_particles, generations, c1, c2, w_ini, w_e, w_s, eps1, eps2, k_mut,
        sigma_d, f_d`` (defaults in ``PSO_DEFAULTS``).

    Returns
    -------
    CircleFitResult
        ``history`` in data units (the best width after each generation).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 2 * np.pi, 36, endpoint=False)
    >>> pts = np.c_[np.cos(t), np.sin(t)] * (1 + 0.01 * np.cos(3 * t))[:, None]
    >>> res = pso_circle(pts, seed=1)
    >>> res.method, len(res.history), res.evaluations
    ('PSO', 281, 11240)
    >>> abs(res.ront - 0.02) < 1e-9          # the exact minimum zone here is 0.02
    True
    """
    unknown = sorted(set(options) - set(PSO_DEFAULTS))
    if unknown:
        from reference import InvalidInputError
        raise InvalidInputError(f"unknown option(s) {', '.join(unknown)}; allowed: "
                                f"{', '.join(sorted(PSO_DEFAULTS))}, k, rng, seed, start")
    opts = check_pso_options({**PSO_DEFAULTS, **options})
    gen, used_seed = resolve_rng(seed, rng)
    prob = CircleProblem(points, start)
    if k is None:
        k = prob.width_start if prob.width_start > 0 else 1.0
    k = check_real("k", k, low=0)
    best, _, hist, evaluations, _ = adaptive_pso(
        lambda x: prob.widths(k * x) / k, 2, gen, **opts, progress=progress)
    return prob.result("PSO", k * best, history=[h * k for h in hist],
                       evaluations=evaluations, seed=used_seed,
                       options={**opts, "k": float(k)})
