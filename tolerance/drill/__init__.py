"""PCB micro-drill measurement (seeds 000 and 001): margin ellipse, cutting edges, corners.

Measurement
    measure_drill, DrillMeasurement, Corner, EdgeLine, fit_line, seed001_corner_value,
    SEED_SCALE_UM_PER_PX
Defects (seed 000 sec. I: eccentricity, rounded corners, lip straightness, chips)
    inspect_defects, DrillDefects, Departure, LipStraightness, Eccentricity,
    DefectDecision, DEFAULT_TOLERANCE_UM, DEFAULT_CHIP_THRESHOLD_PX
Images
    render_drill, DrillGeometry, Notch, RenderedDrill, drill_truth, save_rendered,
    extract_edges, refine_edges, separate_outline, OutlineParts, measure_drill_image,
    DrillImageMeasurement, read_image, overlay
Limits and formats
    MAX_IMAGE_PIXELS (25 megapixels, rendered or read), IMAGE_FORMATS (synthetic images),
    OVERLAY_FORMATS (overlay pictures)
"""

from ._measure import (SEED_SCALE_UM_PER_PX, Corner, DrillMeasurement, EdgeLine, fit_line,
                       measure_drill, seed001_corner_value)
from ._render import (IMAGE_FORMATS, MAX_IMAGE_PIXELS, DrillGeometry, Notch, RenderedDrill,
                      drill_truth, render_drill, save_rendered)
from ._defects import (DEFAULT_CHIP_THRESHOLD_PX, DEFAULT_TOLERANCE_UM, DefectDecision, Departure,
                       DrillDefects, Eccentricity, LipStraightness, inspect_defects)

__all__ = [
    "measure_drill", "DrillMeasurement", "Corner", "EdgeLine", "fit_line",
    "seed001_corner_value", "SEED_SCALE_UM_PER_PX",
    "render_drill", "DrillGeometry", "Notch", "RenderedDrill", "drill_truth", "save_rendered",
    "MAX_IMAGE_PIXELS", "IMAGE_FORMATS",
    "inspect_defects", "DrillDefects", "Departure", "LipStraightness", "Eccentricity",
    "DefectDecision", "DEFAULT_TOLERANCE_UM", "DEFAULT_CHIP_THRESHOLD_PX",
]
from ._edges import refine_edges
from ._image import (OVERLAY_FORMATS, DrillImageMeasurement, OutlineParts, extract_edges,
                     measure_drill_image, overlay, read_image, separate_outline)

__all__ += ["extract_edges", "refine_edges", "separate_outline", "measure_drill_image",
            "DrillImageMeasurement", "OutlineParts", "read_image", "overlay", "OVERLAY_FORMATS"]
