"""Sanger network with lateral connections (APEX, Kung and Diamantaras) of seed 001.

Two variants of the same network (eqs. 6-9), docs/sanger.md:

* ``variant="inverse"`` (default, ours): the network learns from the inputs
  ``z_i = C w_i`` with ``C = (R/n + s I)^-1``, whose correlation matrix is ``C`` itself,
  so the minor component of ``R`` is the *first* (principal) neuron and needs no
  deflation; a second neuron, laterally connected to the first, measures the separation
  ``lambda_5 / lambda_6`` that decides whether the published thresholds mean anything.
* ``variant="published"``: six neurons on the ``w_i`` themselves in order of decreasing
  eigenvalue, the sixth the minor component, with the rates used before (kept for the
  record: it does not reach the minor component at the published thresholds).
"""

from __future__ import annotations

import math

import numpy as np

from reference import InvalidInputError

from ._common import (ConicProblem, check_mode, check_positive_int, check_real, resolve_rng,
                      sin_angle)

__all__ = ["sanger_ellipse"]

_HEBBIAN = ("oja", "seed")
_VARIANTS = ("inverse", "published")
FLOOR = 1e-10
#: default eta of each variant (the published variant's is the rate used before)
_ETA = {"inverse": 1.0, "published": 0.5}
#: largest per-epoch contraction of the minor neuron for which the eps2 rule bounds the
#: remaining angle by eps2 itself: eps2 kappa / (1 - kappa) <= eps2  <=>  kappa <= 1/2
MAX_CONTRACTION = 0.5


def sanger_ellipse(points, *, seed=None, rng=None, coordinates: str = "normalised",
                   eps1: float = 0.002, eps2: float = 0.0001, eta: float | None = None,
                   tau: float = 1000.0, max_epochs: int = 20000, hebbian: str = "oja",
                   mode: str = "online", variant: str = "inverse"):
    """Ellipse coefficients as the minor component learnt by the APEX network of seed 001.

    The network (eqs. 6-9): neuron ``j`` has forward weights ``v_j`` and lateral weights
    ``m_j`` from the neurons already trained (``V`` = their weight vectors); its output is
    ``y_j = v_j . x + m_j . Y`` with ``Y = V x`` for an input vector ``x``; learning::

        dv_j = beta  (y_j x - y_j^2 v_j)        Hebbian (Oja's stabiliser, eq. 8)
        dm_j = -gamma (y_j Y + y_j^2 m_j)       anti-Hebbian (eq. 9)

    and neuron ``j`` converges to the ``j``-th eigenvector of the inputs' correlation
    matrix in order of *decreasing* eigenvalue (eq. 11).  The ellipse is the eigenvector
    of the *smallest* eigenvalue of ``R = sum_i w_i w_i^T``, ``w_i = [X^2, XY, Y^2, X, Y,
    1]`` (eqs. 1-5): the minor component.

    **variant="inverse" (default; ours).**  The inputs are ``z_i = C w_i`` with
    ``C = (R/n + s I)^-1`` (``s = 1e-10 trace(R/n)``, which moves no eigenvector and keeps
    ``C`` finite on exact conic data).  Their correlation matrix is
    ``(1/n) sum z_i z_i^T = C (R/n) C ~ C``, whose *largest* eigenvalue ``1/(mu_6 + s)``
    belongs to the minor eigenvector of ``R`` (``mu_k = lambda_k / n``): the first neuron
    learns the ellipse directly, as a principal component, with no deflation.  Rates
    ``beta = gamma = eta_t / P`` with ``P`` the neuron's output power ``<y^2>`` (its
    eigenvalue estimate, i.e. ``eta_0`` tied to ``1/lambda_max`` of what it sees) and
    ``eta_t = eta / (1 + t / tau)``, ``eta = 1``, ``tau = 1000`` epochs (the paper's
    "proportional to 1/t"; constant over the few epochs needed).  The effective weight
    vector is rescaled to unit norm after every epoch.  In batch form an epoch with
    ``eta_t = 1`` is exactly one step of inverse iteration, so the angle to the minor
    eigenvector contracts per epoch by ``kappa = (1 - eta_t) + eta_t mu_6 / mu_5``; online
    (per-sample updates, the epoch's order a seeded permutation swept forward then
    backward) by ``kappa = exp(-eta_t (1 - mu_6 / mu_5))``.  Neuron 1 stops when the change
    of its unit weight vector in an epoch is below ``eps2``, which then bounds the
    remaining angle by ``eps2 kappa / (1 - kappa)``.

    The second neuron (lateral weights to the first; ``v_2`` random in the orthogonal
    complement of ``v_1`` and ``m_2 = -(V C V^T)^-1 V C v_2``, so that it starts
    decorrelated from neuron 1 with small lateral weights) learns ``1/(mu_5 + s)``; it stops
    when its output power changes by less than ``eps1`` (relative) in an epoch: the power is
    all that is used of this neuron, and ``eps1`` is the published threshold on output
    statistics.  (The published correlation test does not apply to it: the APEX fixed
    point is the Euclidean complement of neuron 1, whose output correlation with neuron 1
    is ``delta / sqrt(mu_6 / mu_5)`` for an error ``delta`` of neuron 1, e.g. 6e-3 for the
    online ``delta`` ~ 2e-5 on the drill margins: it measures neuron 1, amplified ~300
    times, while the power is off by only ``delta^2 mu_5 / mu_6`` ~ 4e-5.)  From the two powers the network estimates ``kappa``; when
    ``kappa > 1/2`` the eps2 rule no longer bounds the angle by ``eps2`` (batch: the two
    smallest eigenvalues of ``R`` closer than ``lambda_5 / lambda_6 = 2``, online
    ``1 / (1 - ln 2) = 3.26``), and
    at ``lambda_5 / lambda_6 < 1 / (1 - eps2)`` it would stop at any angle: the network
    cannot separate the minor component, and the result says so (``converged=False``).

    **variant="published"** keeps the network used before, as the record of what the
    published form does: six neurons on ``w_i``, the sixth the minor component, ``beta =
    gamma = eta / (<y_j^2> (1 + t/tau))`` (``eta = 0.5``), random lateral weights in
    ``(-0.1, 0.1)``, online per-sample updates in a fresh seeded order every epoch.  With the
    published thresholds it stops the principal neurons ~1e-4 off and the sixth neuron,
    the Euclidean complement of the five, lands far from the minor component (measured in
    docs/sanger.md and docs/fitters.md).

    Parameters
    ----------
    points : array_like, shape (n, 2)
    seed, rng
        Seed (recorded) or generator; the initial forward weights are random
        ("随机选取网络的前向与侧向连接权值的初始值"): ``v_j`` uniform in ``(-1, 1)^6``,
        normalised; published variant also ``m_j`` uniform in ``(-0.1, 0.1)``; online also
        the visiting order.
    coordinates : {"normalised", "raw"}
        Default ``"normalised"`` (centred, unit RMS radius; Hartley's normalisation up to
        the factor ``sqrt 2``).  On raw pixel coordinates ``R`` has a condition number near
        1e16: the published network's sixth neuron has no usable signal, the inverse
        variant lands ~1e-7 rad off (100 times farther than normalised).
    eps1 : float
        Published threshold 0.002 on the output statistics.  Published variant: a neuron
        with lateral weights may stop only when every correlation coefficient
        ``|<y_j y_k>| / sqrt(<y_j^2><y_k^2>)`` with the earlier neurons is below ``eps1``;
        inverse variant: the detector stops when its output power changes by less than
        ``eps1`` (relative) in an epoch.
    eps2 : float
        Published threshold 0.0001 on the weight change in an epoch: of the unit weight
        vector (inverse variant, neuron 1), of the effective weight vector relative to its
        norm (published variant).
    eta, tau : float
        ``eta_t = eta / (1 + t / tau)``; ``eta`` in ``(0, 1]``, default 1 (inverse) or 0.5
        (published).  Online, ``t`` is the number of updates divided by ``n``.
    max_epochs : int
        Per neuron.
    hebbian : {"oja", "seed"}
        Stabilising term ``y_j^2 v_j`` (Oja, Kung; default) or ``y_j^2 v_j / (v_j . v_j)`` as
        printed in eq. (8); ``"seed"`` only with ``variant="published"``.
    mode : {"online", "batch"}
        Per-sample updates (default, as published) or one mean step per epoch.
    variant : {"inverse", "published"}
        See above.

    Returns
    -------
    ConicFitResult
        ``coefficients_fit``: the minor neuron's effective weight vector ``v + V^T m``
        (normalised).  ``extra`` (inverse): ``epochs`` of each neuron,
        ``eigenvalue_estimates`` (``lambda_6, lambda_5`` of ``R`` from the output powers),
        ``separation`` (``(lambda_5 + n s) / (lambda_6 + n s)``, i.e. ``lambda_5 /
        lambda_6`` unless ``lambda_6`` is below ~1e-9 of the trace), ``contraction`` (``kappa``)
        and ``angle_bound`` (``eps2 kappa / (1 - kappa)``: what the stopping rule implies,
        a model bound, not a proof).  Published: ``angle_v6``, ``lateral_norm``, ``epochs``,
        ``eigenvalue_estimates`` of the six neurons.  ``history``: the Rayleigh quotient
        (in ``R``) of the current neuron's effective vector after every epoch.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> t = rng.uniform(0, 2 * np.pi, 100)
    >>> pts = np.c_[2 * np.cos(t), np.sin(t)] + 0.01 * rng.standard_normal((100, 2))
    >>> res = sanger_ellipse(pts, seed=0, mode="batch")      # the published thresholds
    >>> res.converged, res.angle < 1e-6, dict(res.extra)["separation"] > 100
    (True, True, True)
    >>> res = sanger_ellipse(pts, seed=0)                    # online, as published
    >>> res.converged, res.angle < 1e-3
    (True, True)

    The network as published meets the same thresholds 1e-6 to 1e-3 rad away (and on the
    drill margins does not meet them, docs/sanger.md):

    >>> old = sanger_ellipse(pts, seed=0, mode="batch", variant="published")
    >>> old.converged, 1e-6 < old.angle < 1e-3
    (True, True)

    Collinear points: the three smallest eigenvalues of ``R`` are equal (zero), no network
    can pick one minor component, and the result says so:

    >>> s = np.linspace(0, 1, 20)
    >>> bad = sanger_ellipse(np.c_[s, 2 * s + 1], seed=0, mode="batch")
    >>> bad.converged, "too close" in bad.message
    (False, True)
    """
    if variant not in _VARIANTS:
        raise InvalidInputError(f"variant must be one of {', '.join(map(repr, _VARIANTS))}; "
                                f"got {variant!r}")
    eps1 = check_real("eps1", eps1, low=0)
    eps2 = check_real("eps2", eps2, low=0)
    eta = check_real("eta", _ETA[variant] if eta is None else eta, low=0, high=1,
                     high_open=False)
    tau = check_real("tau", tau, low=0)
    max_epochs = check_positive_int("max_epochs", max_epochs, 1)
    if hebbian not in _HEBBIAN:
        raise InvalidInputError(f"hebbian must be one of {', '.join(map(repr, sorted(_HEBBIAN)))}; "
                                f"got {hebbian!r}")
    if hebbian != "oja" and variant != "published":
        raise InvalidInputError(f"hebbian={hebbian!r} needs variant='published'; the inverse "
                                "variant uses Oja's stabiliser")
    mode = check_mode(mode)
    gen, used_seed = resolve_rng(seed, rng)
    prob = ConicProblem(points, "ellipse", coordinates)
    if variant == "published":
        return _published(prob, gen, used_seed, eps1=eps1, eps2=eps2, eta=eta, tau=tau,
                          max_epochs=max_epochs, hebbian=hebbian, mode=mode,
                          coordinates=coordinates)
    return _inverse(prob, gen, used_seed, eps1=eps1, eps2=eps2, eta=eta, tau=tau,
                    max_epochs=max_epochs, mode=mode, coordinates=coordinates)


def _inverse(prob, gen, used_seed, *, eps1, eps2, eta, tau, max_epochs, mode, coordinates):
    """The network on the inputs ``z_i = C w_i``: neuron 1 the minor component, neuron 2
    the separation detector (see :func:`sanger_ellipse`)."""
    n, d = prob.n, prob.dim
    Rm = prob.R / n
    shift = FLOOR * float(np.trace(Rm))
    C = np.linalg.solve(Rm + shift * np.eye(d), np.eye(d))
    C = 0.5 * (C + C.T)
    Z = prob.W @ C if mode == "online" else None
    V = np.zeros((0, d))
    powers, epochs, oks, etas = [], [], [], []
    history = []
    evaluations = 0
    for j in range(2):
        v = gen.uniform(-1.0, 1.0, d)
        if j:   # random in the orthogonal complement of neuron 1, lateral weights decorrelating
            v -= V.T @ np.linalg.solve(V @ V.T, V @ v)
        v /= np.linalg.norm(v)
        m = -np.linalg.solve(V @ C @ V.T, V @ C @ v) if j else np.zeros(0)
        if mode == "online":
            v, m, veff, P, t, ok, used, eta_t = _inverse_online(
                Z, C, V, v, m, gen, eta=eta, tau=tau, eps1=eps1, eps2=eps2,
                max_epochs=max_epochs, detector=j == 1, history=history, Rm=Rm, n=n)
        else:
            v, m, veff, P, t, ok, used, eta_t = _inverse_batch(
                C, V, v, m, eta=eta, tau=tau, eps1=eps1, eps2=eps2, max_epochs=max_epochs,
                detector=j == 1, history=history, Rm=Rm, n=n)
        evaluations += used
        epochs.append(t)
        oks.append(ok)
        etas.append(eta_t)
        powers.append(P)
        V = np.vstack([V, veff / np.linalg.norm(veff)])
    rho = min(powers[1] / powers[0], 1.0) if powers[0] > 0 else 1.0
    eta_t = etas[0]
    kappa = (math.exp(-eta_t * (1.0 - rho)) if mode == "online"
             else (1.0 - eta_t) + eta_t * rho)
    bound = eps2 * kappa / (1.0 - kappa) if kappa < 1.0 else math.inf
    lam6 = max(n * (1.0 / powers[0] - shift), 0.0)
    lam5 = max(n * (1.0 / powers[1] - shift), 0.0)
    # (lambda_5 + n s) / (lambda_6 + n s): the ratio that sets kappa (s is negligible
    # unless lambda_6 is ~1e-10 of the trace, e.g. exact conic data)
    separation = powers[0] / powers[1] if powers[1] > 0 else math.inf
    sep_txt = f"lambda_5/lambda_6 = {separation:.6g} (network estimate)"
    late = [str(i + 1) for i, ok in enumerate(oks) if not ok]
    if kappa > MAX_CONTRACTION:
        message = (f"the two smallest eigenvalues of R are too close for the thresholds: "
                   f"{sep_txt}; the minor neuron contracts by only {kappa:.4g} per epoch, "
                   f"so eps2 = {eps2:g} bounds its angle by {bound:.3g} rad only"
                   + ("; it cannot separate the minor component at all" if
                      1.0 - rho < eps2 else "")
                   + (f" (max_epochs reached for neuron(s) {', '.join(late)})" if late else ""))
    elif late:
        message = "max_epochs reached before eps1/eps2 for neuron(s) " + ", ".join(late)
    else:
        message = (f"the minor neuron met eps2 after {epochs[0]} epochs and the detector "
                   f"eps1 after {epochs[1]}; {sep_txt}: the angle is bounded by "
                   f"{bound:.3g} rad")
    ok = all(oks) and kappa <= MAX_CONTRACTION
    extra = (("epochs", tuple(epochs)),
             ("eigenvalue_estimates", (float(lam6), float(lam5))),
             ("separation", float(separation)), ("contraction", float(kappa)),
             ("angle_bound", float(bound)))
    return prob.result("Sanger/APEX", V[0], history=history, evaluations=evaluations,
                       converged=ok, message=message, seed=used_seed,
                       options=dict(eps1=eps1, eps2=eps2, eta=eta, tau=tau,
                                    max_epochs=max_epochs, hebbian="oja",
                                    coordinates=coordinates, mode=mode, variant="inverse"),
                       extra=extra)


def _epoch_end(v, m, V, veff, P, C, Rm, n, history, *, detector, eps1, eps2):
    """Rescale ``(v, m)`` so that the effective vector has unit norm, record its Rayleigh
    quotient in ``R``, apply the stopping rule: eps2 on the change of the minor neuron's
    unit vector; eps1 on the relative change of the detector's output power (the only
    thing used of it).  Returns ``(v, m, veff, P, scale, stop)``."""
    v = np.asarray(v, dtype=float)
    m = np.asarray(m, dtype=float)
    new = v + V.T @ m
    s = float(np.linalg.norm(new))
    v, m, new = v / s, m / s, new / s
    change = float(np.linalg.norm(new - veff))
    P_new = float(new @ C @ new)
    history.append(float(new @ Rm @ new) * n)
    stop = abs(P_new - P) < eps1 * P_new if detector else change < eps2
    return v, m, new, P_new, s, stop


def _inverse_batch(C, V, v, m, *, eta, tau, eps1, eps2, max_epochs, detector, history, Rm, n):
    """One neuron, one mean step per epoch (eq. 10): ``<y z> = C veff``."""
    veff = v + V.T @ m
    s = np.linalg.norm(veff)
    v, m, veff = v / s, m / s, veff / s
    P = float(veff @ C @ veff)
    ok = False
    t = 0
    eta_t = eta
    for t in range(1, max_epochs + 1):
        eta_t = eta / (1.0 + t / tau)
        Cv = C @ veff
        P = float(veff @ Cv)
        rate = eta_t / P
        v, m, veff, P, _, ok = _epoch_end(v + rate * (Cv - P * v), m - rate * (V @ Cv + P * m),
                                          V, veff, P, C, Rm, n, history, detector=detector,
                                          eps1=eps1, eps2=eps2)
        if ok:
            break
    return v, m, veff, P, t, ok, t, eta_t


def _inverse_online(Z, C, V, v, m, gen, *, eta, tau, eps1, eps2, max_epochs, detector,
                    history, Rm, n):
    """One neuron, an update after every input ``z_i`` (eqs. 6-9), rates
    ``beta_k = gamma_k = eta / (P (n + k / tau))`` after ``k`` updates, ``P`` the previous
    epoch's mean output power (the running mean in the first epoch); epoch ``2i + 1``
    visits a fresh seeded permutation, epoch ``2i + 2`` the same one backwards."""
    lat = (Z @ V.T).tolist()
    rows = Z.tolist()
    jm = V.shape[0]
    veff = v + V.T @ m
    s = np.linalg.norm(veff)
    v = [float(x) / s for x in v]
    m = [float(x) / s for x in m]
    veff = veff / s
    Pprev = None
    P = float(veff @ C @ veff)
    k = 0
    ok = False
    t = 0
    order = None
    for t in range(1, max_epochs + 1):
        if t % 2:
            order = gen.permutation(n).tolist()
        seq = order if t % 2 else order[::-1]
        acc = 0.0
        for cnt, i in enumerate(seq, 1):
            z = rows[i]
            Y = lat[i]
            y = sum(a * b for a, b in zip(v, z)) + sum(a * b for a, b in zip(m, Y))
            y2 = y * y
            acc += y2
            power = Pprev if Pprev is not None else acc / cnt
            rate = eta / (power * (n + k / tau))
            k += 1
            ry, rc = rate * y, rate * y2
            v = [a - rc * a + ry * b for a, b in zip(v, z)]
            if jm:
                m = [a - ry * b - rc * a for a, b in zip(m, Y)]
        v, m, veff, P, s, ok = _epoch_end(v, m, V, veff, P, C, Rm, n, history,
                                          detector=detector, eps1=eps1, eps2=eps2)
        Pprev = acc / n / (s * s)
        if ok:
            break
        v, m = v.tolist(), m.tolist()
    return np.asarray(v), np.asarray(m), veff, P, t, ok, k, eta / (1.0 + k / (n * tau))


def _published(prob, gen, used_seed, *, eps1, eps2, eta, tau, max_epochs, hebbian, mode,
               coordinates):
    """The network as published: six neurons on ``R`` in order of decreasing eigenvalue,
    the sixth the minor component (the behaviour before the ``"inverse"`` variant)."""
    Rm = prob.R / prob.n  # correlation matrix of the inputs (averaged Hebbian products)
    d = prob.dim
    # power floor: exact conic data have lambda_min = 0 and the normalised rate would be
    # infinite; below ~1e-10 trace the sixth neuron's signal is rounding noise anyway
    floor = FLOOR * float(np.trace(Rm))
    V = np.zeros((0, d))
    history, epochs, powers = [], [], []
    all_converged = True
    evaluations = 0
    v = m = veff = None
    with np.errstate(over="ignore", invalid="ignore"):
        for j in range(d):
            v = gen.uniform(-1.0, 1.0, d)
            v /= np.linalg.norm(v)
            m = gen.uniform(-0.1, 0.1, j)
            ok = False
            veff = v + V.T @ m
            if mode == "online":
                v, m, veff, t, ok, used = _online_neuron(
                    prob, Rm, V, v, m, gen, eta=eta, tau=tau, eps1=eps1, eps2=eps2,
                    max_epochs=max_epochs, floor=floor, oja=hebbian == "oja",
                    history=history)
                evaluations += used
            else:
                for t in range(1, max_epochs + 1):
                    Rv = Rm @ veff                     # <y_j w>
                    s2 = float(veff @ Rv)              # <y_j^2>
                    yY = V @ Rv                        # <y_j Y>
                    rate = eta / (max(s2, floor) * (1.0 + t / tau))
                    if hebbian == "oja":
                        dv = rate * (Rv - s2 * v)
                    else:
                        dv = rate * (Rv - s2 * v / (v @ v))
                    dm = -rate * (yY + s2 * m)
                    v = v + dv
                    m = m + dm
                    new = v + V.T @ m
                    evaluations += 1
                    if not np.all(np.isfinite(new)):
                        break
                    change = float(np.linalg.norm(new - veff) / np.linalg.norm(new))
                    veff = new
                    history.append(float(veff @ Rm @ veff / (veff @ veff)) * prob.n)
                    if j:
                        py = np.diag(V @ Rm @ V.T)
                        Rn = Rm @ veff
                        corr = np.abs(V @ Rn) / np.sqrt(
                            np.maximum(py * float(veff @ Rn), 1e-300))
                        decorrelated = float(corr.max()) < eps1
                    else:
                        decorrelated = True
                    if change < eps2 and decorrelated:
                        ok = True
                        break
            epochs.append(t)
            if not np.all(np.isfinite(veff)):
                all_converged = False
                message = f"neuron {j + 1} diverged at epoch {t}"
                break
            all_converged &= ok
            u = veff / np.linalg.norm(veff)
            powers.append(float(u @ Rm @ u) * prob.n)
            V = np.vstack([V, u])
        else:
            message = ("all six neurons met eps1/eps2" if all_converged else
                       "max_epochs reached before eps1/eps2 for neuron(s) "
                       + ", ".join(str(i + 1) for i, e in enumerate(epochs) if e >= max_epochs))
    if len(epochs) < d or not np.all(np.isfinite(veff)):
        answer = V[-1] if len(V) else np.ones(d)
    else:
        answer = veff
    extra = (
        ("angle_v6", sin_angle(v, prob.u_min) if np.all(np.isfinite(v)) else float("nan")),
        ("lateral_norm", float(np.linalg.norm(m)) if m is not None else 0.0),
        ("epochs", tuple(epochs)),
        ("eigenvalue_estimates", tuple(powers)),
    )
    return prob.result("Sanger/APEX", answer, history=history, evaluations=evaluations,
                       converged=all_converged, message=message, seed=used_seed,
                       options=dict(eps1=eps1, eps2=eps2, eta=eta, tau=tau,
                                    max_epochs=max_epochs, hebbian=hebbian,
                                    coordinates=coordinates, mode=mode,
                                    variant="published"), extra=extra)




def _online_neuron(prob, Rm, V, v, m, gen, *, eta, tau, eps1, eps2, max_epochs, floor, oja,
                   history):
    """Train one APEX neuron per sample (seed 001 eqs. 6-9): an update after every ``w_i``.

    Each epoch visits the ``n`` vectors once in a fresh seeded random order.  For each:
    ``Y = V w_i`` (the trained neurons' outputs, eq. 6), ``y = v . w_i + m . Y`` (eq. 7),
    ``v += beta (y w_i - y^2 v)`` (eq. 8; ``/ (v . v)`` with ``oja=False``) and
    ``m -= gamma (y Y + y^2 m)`` (eq. 9), with ``beta_k = gamma_k = eta / (P (n + k / tau))``
    after ``k`` updates of this neuron: ``P`` is the neuron's mean output power ``<y^2>``
    over the previous epoch (the running mean during the first), so an epoch of ``n``
    updates takes the batch form's step ``eta / (<y^2> (1 + t / tau))`` and the rate
    decays like ``1/t``.  The stopping rule is the batch one, checked after each epoch.
    Returns ``(v, m, veff, epochs, converged, updates)``.
    """
    n = prob.n
    rows = prob.W.tolist()
    lat = (prob.W @ V.T).tolist()            # Y_i = V w_i, fixed while this neuron learns
    jm = V.shape[0]
    rng_m = range(jm)
    v = [float(x) for x in v]
    m = [float(x) for x in m]
    veff = np.asarray(v) + V.T @ np.asarray(m)
    P = None
    k = 0
    ok = False
    t = 0
    for t in range(1, max_epochs + 1):
        acc = 0.0
        cnt = 0
        v0, v1, v2, v3, v4, v5 = v
        for i in gen.permutation(n).tolist():
            w0, w1, w2, w3, w4, w5 = rows[i]
            Y = lat[i]
            y = v0 * w0 + v1 * w1 + v2 * w2 + v3 * w3 + v4 * w4 + v5 * w5
            for q in rng_m:
                y += m[q] * Y[q]
            y2 = y * y
            acc += y2
            cnt += 1
            power = P if P is not None else acc / cnt
            rate = eta / (max(power, floor) * (n + k / tau))
            k += 1
            ry = rate * y
            rc = rate * y2 if oja else rate * y2 / (
                v0 * v0 + v1 * v1 + v2 * v2 + v3 * v3 + v4 * v4 + v5 * v5)
            v0 += ry * w0 - rc * v0
            v1 += ry * w1 - rc * v1
            v2 += ry * w2 - rc * v2
            v3 += ry * w3 - rc * v3
            v4 += ry * w4 - rc * v4
            v5 += ry * w5 - rc * v5
            ry2 = rate * y2
            for q in rng_m:
                m[q] -= ry * Y[q] + ry2 * m[q]
        v = [v0, v1, v2, v3, v4, v5]
        P = acc / cnt
        new = np.asarray(v) + V.T @ np.asarray(m)
        if not (np.all(np.isfinite(new)) and np.isfinite(P)):
            veff = new
            break
        change = float(np.linalg.norm(new - veff) / np.linalg.norm(new))
        veff = new
        history.append(float(veff @ Rm @ veff / (veff @ veff)) * n)
        if jm:
            py = np.diag(V @ Rm @ V.T)
            Rn = Rm @ veff
            corr = np.abs(V @ Rn) / np.sqrt(np.maximum(py * float(veff @ Rn), 1e-300))
            decorrelated = float(corr.max()) < eps1
        else:
            decorrelated = True
        if change < eps2 and decorrelated:
            ok = True
            break
    return np.asarray(v), np.asarray(m), veff, t, ok, k
