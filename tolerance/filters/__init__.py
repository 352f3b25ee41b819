"""Profile filters and the analysis of closed (roundness) profiles.

Gaussian filter (ISO 16610-21:2011, applied to closed profiles; cut-offs of ISO 12181-2)
    ALPHA, CUTOFFS_UPR, POINTS_PER_CUTOFF, gaussian_weighting, gaussian_transmission
    (``a_k = exp(-pi (alpha k / UPR)**2)``), gaussian_filter_closed (DFT, equiangular),
    check_sampling (at least 7 points per cut-off undulation, no wider gap)
Closed profiles (``_profile.py``)
    ClosedProfile, closed_profile (angles and radial deviations about a centre, ordered by
    angle, resampled onto an equiangular grid by periodic linear interpolation),
    Harmonics, harmonics (DFT amplitudes and phases of orders 1..N, lobing),
    RonParameters, ron_parameters (ISO 12181-1 RONt, RONp, RONv, RONq), reference_radius
Roundness evaluation (``_evaluation.py``)
    RoundnessEvaluation, evaluate_roundness (raw parameters, the filtered profile's four
    reference circles and parameters, harmonics), FILTER_TYPES

Every value computed here is a float64 computation, not a proof: the certificates of
:mod:`reference` cover the reference circles of the points as given.

Examples
--------
>>> from tolerance.filters import gaussian_transmission
>>> float(gaussian_transmission(150, 150))
0.5
"""

from ._evaluation import FILTER_TYPES, RoundnessEvaluation, evaluate_roundness
from ._gaussian import (ALPHA, CUTOFFS_UPR, POINTS_PER_CUTOFF, check_sampling,
                        gaussian_filter_closed, gaussian_transmission, gaussian_weighting)
from ._profile import (EQUIANGULAR_RTOL, ClosedProfile, Harmonics, RonParameters,
                       closed_profile, harmonics, reference_radius, ron_parameters)

__all__ = ["ALPHA", "CUTOFFS_UPR", "POINTS_PER_CUTOFF", "EQUIANGULAR_RTOL", "FILTER_TYPES",
           "gaussian_weighting", "gaussian_transmission", "gaussian_filter_closed",
           "check_sampling", "ClosedProfile", "closed_profile", "Harmonics", "harmonics",
           "RonParameters", "ron_parameters", "reference_radius", "RoundnessEvaluation",
           "evaluate_roundness"]

for _func in (gaussian_weighting, gaussian_transmission, gaussian_filter_closed,
              check_sampling, closed_profile, harmonics, ron_parameters, reference_radius,
              evaluate_roundness):
    _func.__module__ = __name__
del _func
