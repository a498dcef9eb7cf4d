"""Detection: the detector contract, PM groups, the helpers detectors share, and the engine.

The plugin API: a third-party detector imports what it needs from here (and ``pmwatch.hookimpl``),
and tests itself with :func:`pmwatch.testing.check_detector`.
"""

from pmwatch.channels import POSE_JOINT
from pmwatch.detect.base import (
    MAD_TO_SIGMA,
    Detector,
    DetectorClass,
    Interval,
    ParameterError,
    Population,
    StreamDetector,
    Verdicts,
    above,
    check_number,
    floor_vector,
    floors_of,
    nan_median,
    parameter_mask,
    quiet_nan,
)
from pmwatch.detect.group import Context, History, PMGroup, log_spread

__all__ = [
    "MAD_TO_SIGMA",
    "POSE_JOINT",
    "Context",
    "Detector",
    "DetectorClass",
    "History",
    "Interval",
    "PMGroup",
    "ParameterError",
    "Population",
    "StreamDetector",
    "Verdicts",
    "above",
    "check_number",
    "floor_vector",
    "floors_of",
    "log_spread",
    "nan_median",
    "parameter_mask",
    "quiet_nan",
]
