"""Real-coded genetic algorithm for circularity (seed 002: Cui, Che and Ye)."""

from __future__ import annotations

import numpy as np

from ._circle import CircleProblem
from ._common import check_positive_int, check_real, resolve_rng

__all__ = ["ga_circle"]


def ga_circle(points, *, seed=None, rng=None, pop_size: int = 30, pcrossover: float = 0.35,
              pmutation: float = 0.06, generations: int = 20, k: float | None = None,
              start=None, progress=None):
    """Minimum-zone circularity by the genetic algorithm of Cui, Che and Ye (seed 002).

    The chromosome is the centre offset ``v = [da, db]`` from the least-squares centre
    ``(a, b)`` (seed 002 section 4(1)), real-coded, genes drawn uniformly in ``(-k, k)``.
    Objective ``G = max_j r_j - min_j r_j`` with ``r_j = |p_j - (a + da, b + db)|``
    (eqs. 2-3), fitness ``1 / G`` (eq. 4).  One generation:

    1. roulette-wheel selection: ``p_k = eval_k / sum eval`` and cumulative ``q_k``
       (eqs. 6-9); spin ``pop_size`` times, pick the first ``k`` with ``q_{k-1} < r <= q_k``;
    2. arithmetic crossover: ``pop_size // 2`` times draw ``r``; if ``r < pcrossover``
       pick two chromosomes at random and replace them by ``lam v_i + (1 - lam) v_j`` and
       ``(1 - lam) v_i + lam v_j`` with a fresh uniform ``lam`` (eqs. 10-11);
    3. mutation: every gene is replaced, with probability ``pmutation``, by a new uniform
       number in ``(-k, k)`` (section 4(6)).

    The answer is the best chromosome evaluated in any generation (the paper reports the
    best one, found "at the eighteenth generation"); ``r = (r_max + r_min) / 2`` (eq. 5).
    There is no elitism, as in the paper.

    Parameters
    ----------
    points : array_like, shape (n, 2)
    seed : int, optional
        Seed of :func:`numpy.random.default_rng`; recorded in the result.  Without ``seed``
        and ``rng`` a fresh seed is drawn and recorded.
    rng : numpy.random.Generator, optional
        Used as given instead of ``seed``.
    pop_size, pcrossover, pmutation, generations
        POP-SIZE 30, PCROSSOVER 0.35, PMUTATION 0.06 and 20 generations as published.
    k : float, optional
        Half-width of the gene range.  The paper leaves it to "the practical problem";
        the default is the zone width of the least-squares circle, ``w_LS``: moving the
        centre by ``delta`` changes every radius by at most ``|delta|``, and on a circle
        sampled all round a centre farther than about ``w_LS`` from the LS centre has a
        wider zone than the LS circle itself, so the minimum-zone centre lies in the box.
    start : (float, float), optional
        The centre the chromosomes are offsets from; default the least-squares centre
        (Gauss-Newton).  The paper's own start was that centre rounded to four decimals,
        ``(0.0356, -0.0536)`` on the Jywe data (see docs/fitters.md).
    progress : callable, optional
        Called as ``progress(g, generations)`` after generation ``g = 1, ...``; it does
        not change the result (``tolerance circle --fitters`` draws a bar with it).

    Returns
    -------
    CircleFitResult
        ``history[g]`` is the best width after generation ``g`` (``g = 0``: the initial
        population); ``evaluations = pop_size * (generations + 1)``.

    Notes
    -----
    Coordinates: the points are translated to the LS centre before the radii are
    computed (the genes *are* offsets from it, so this is the published algorithm exactly;
    it only avoids cancellation for data far from the origin).  No scaling is needed:
    the algorithm is equivariant under scaling when ``k`` scales with the data, which the
    default does.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 2 * np.pi, 36, endpoint=False)
    >>> pts = np.c_[np.cos(t), np.sin(t)] * (1 + 0.01 * np.cos(3 * t))[:, None]
    >>> res = ga_circle(pts, seed=1)
    >>> res.method, len(res.history), res.evaluations
    ('GA', 21, 630)
    >>> 0.02 <= res.ront < 0.025           # the exact minimum zone here is 0.02
    True
    >>> ga_circle(pts, seed=1) == res     # reproducible from the seed
    True
    >>> seen = []
    >>> ga_circle(pts, seed=1, progress=lambda g, n: seen.append(g)) == res, seen[-1]
    (True, 20)
    """
    pop_size = check_positive_int("pop_size", pop_size, 2)
    generations = check_positive_int("generations", generations, 0)
    pcrossover = check_real("pcrossover", pcrossover, low=0, high=1, low_open=False,
                            high_open=False)
    pmutation = check_real("pmutation", pmutation, low=0, high=1, low_open=False,
                           high_open=False)
    gen, used_seed = resolve_rng(seed, rng)
    prob = CircleProblem(points, start)
    if k is None:
        k = prob.width_start if prob.width_start > 0 else 1.0
    k = check_real("k", k, low=0)

    pop = gen.uniform(-k, k, size=(pop_size, 2))
    G = prob.widths(pop)
    evaluations = pop_size
    best_i = int(np.argmin(G))
    best, best_G = pop[best_i].copy(), float(G[best_i])
    history = [best_G]
    tiny = np.finfo(float).tiny
    for _ in range(generations):
        # (4) roulette wheel on fitness 1/G, cumulative probabilities q_k
        fit = 1.0 / np.maximum(G, tiny)
        q = np.cumsum(fit / fit.sum())
        q[-1] = 1.0
        spins = gen.random(pop_size)
        pop = pop[np.searchsorted(q, spins, side="left")]
        # (5) arithmetic crossover
        for _ in range(pop_size // 2):
            if gen.random() < pcrossover:
                i, j = gen.choice(pop_size, size=2, replace=False)
                lam = gen.random()
                vi, vj = pop[i].copy(), pop[j].copy()
                pop[i] = lam * vi + (1 - lam) * vj
                pop[j] = (1 - lam) * vi + lam * vj
        # (6) random-reset mutation of single genes
        mask = gen.random(pop.shape) < pmutation
        n_mut = int(mask.sum())
        if n_mut:
            pop[mask] = gen.uniform(-k, k, size=n_mut)
        G = prob.widths(pop)
        evaluations += pop_size
        i = int(np.argmin(G))
        if G[i] < best_G:
            best, best_G = pop[i].copy(), float(G[i])
        history.append(best_G)
        if progress is not None:
            progress(len(history) - 1, generations)

    options = dict(pop_size=pop_size, pcrossover=pcrossover, pmutation=pmutation,
                   generations=generations, k=float(k))
    return prob.result("GA", best, history=history, evaluations=evaluations,
                       seed=used_seed, options=options)
