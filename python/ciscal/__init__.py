"""ciscal: pivot calibration of tracked tools, as the program pivot_app does it.

    import ciscal
    rec = ciscal.read_poses("recording/")          # any format pivot_app reads
    cal = ciscal.pivot_calibration(rec.matrices)   # or pivot_calibration(rec)
    cal.tip, cal.post, cal.post_semi_axes_95_mm
    ciscal.write_calibration(cal, "tip.xml")       # PLUS, ITK, matrix, JSON

Bad input raises ValueError (the library's message) or TypeError (wrong
type, dtype or keyword). See docs/python.md.
"""

from ciscal._ciscal import (Digitization, LandmarkRegistration,
                            PivotCalibration, Recording, calibration_formats,
                            default_options, pose_formats)
from ciscal import _ciscal

__all__ = [
    "PivotCalibration", "Recording", "pivot_calibration", "read_poses",
    "read_pivot_recording", "write_calibration", "default_options",
    "calibration_formats", "pose_formats", "register", "digitize",
    "Digitization", "LandmarkRegistration",
]


def pivot_calibration(matrices, **options):
    """Pivot calibration of an N x 4 x 4 array of tool-to-tracker poses (mm;
    float64 or float32, any memory order) or of a Recording.

    Keywords are pivot_app's flags (method, model, registration, loss,
    loss_scale="auto" or mm, loss_scale2, seed, noise_sigma, max_iterations,
    min_rotation_deg, min_translation_mm, tracker, tracker_accuracy_mm,
    tracker_correlation_mm, min_spin_deg); their defaults, default_options(),
    are the library's CalibrationOptions{}. Returns a PivotCalibration: tip,
    post, tip_covariance, post_covariance, tip_semi_axes_95_mm,
    post_semi_axes_95_mm (the headline, total uncertainty), rejected,
    residuals_mm, static, transit, loss_scale_mm, notes, to_dict() (pivot_app
    --format=json) and report_text().
    """
    return _ciscal.pivot_calibration(matrices, **options)


def read_poses(path, tool=None, transform=None, format="auto"):
    """Reads a pose recording as pivot_app --poses does: NDI ToolTracker or
    NDI Track CSV (`tool`: a part of the tool's name, port or serial), PLUS
    sequences (.mha, .nrrd; `transform`, e.g. "StylusToReference", composed
    from the file's transforms when needed), 4x4 matrices (a file or a folder
    of files). `format`: one of pose_formats().

    Returns a Recording: .matrices (N x 4 x 4 float64), .frame_ids (each
    frame as the user knows it: file name, frame number), .frame_numbers,
    .source, .notes. Pass it to pivot_calibration() to get exactly what
    pivot_app reports for the file (markers of an NDI CSV included).
    """
    return _ciscal.read_poses(path, tool or "", transform or "", format)


def read_pivot_recording(empivot=None, optpivot=None, calbody=None,
                         calreadings=None, poses=None, tool=None,
                         transform=None, format="auto", spin=None,
                         registration=None):
    """Reads any recording pivot_app takes, under its flag names: exactly one
    of empivot (optionally corrected for EM distortion with calreadings and
    calbody), optpivot with calbody, or poses; and optionally a spin
    recording (for the full tool-tip frame). Returns a Recording for
    pivot_calibration()."""
    if registration is None:
        registration = default_options()["registration"]
    return _ciscal.read_pivot_recording(
        empivot or "", optpivot or "", calbody or "", calreadings or "",
        poses or "", tool or "", transform or "", format, spin or "",
        registration)


def write_calibration(result, path, format=None, from_frame="StylusTip",
                      to_frame="Stylus"):
    """Writes the calibration as pivot_app --output does: format one of
    calibration_formats() (default: from the extension: .xml PLUS, .tfm ITK,
    .txt/.4x4 matrix, .json the report). Refuses to overwrite the recording
    it came from. Returns the line pivot_app prints about it."""
    return _ciscal.write_calibration(result, path, format, from_frame,
                                     to_frame)


def digitize(matrices, posts="auto", tip=None, frame_rate_hz=None,
             pivot_gate_mm=None, min_shaft_motion_mm=None, **options):
    """pivot_app --pivots: a landmark-digitizing recording (an N x 4 x 4
    array or a Recording) that pivots on several points in turn: finds the
    pivot episodes and posts and solves one tip and all posts jointly.
    posts: "auto" or the number required; tip: (x, y, z) already known (then
    the posts are just digitized); frame_rate_hz, pivot_gate_mm,
    min_shaft_motion_mm: None for the library's defaults (20 Hz, 1.5 mm,
    30 mm); options: pivot_calibration's (model, loss, loss_scale, tracker,
    ...). Returns a Digitization: tip, posts (P x 3), tip_semi_axes_95_mm,
    post_semi_axes_95_mm, rejected, residuals_mm, to_dict() (pivot_app
    --pivots --format=json), report_text()."""
    return _ciscal.digitize(matrices, posts, tip, frame_rate_hz,
                            pivot_gate_mm, min_shaft_motion_mm, **options)


def register(moving, fixed, targets=None, covariances=None,
             moving_labels=None, fixed_labels=None, **options):
    """register_app: the landmarks `moving` onto `fixed`, each a path (CSV
    x,y,z or label,x,y,z, 3D Slicer .fcsv or .mrk.json, a posts JSON such as
    digitize's report) or an N x 3 array (optionally labelled: paired by
    label when both are). targets: points (path or array) at which to
    predict the TRE; covariances: a path of per-pair localisation
    covariances. options: registration ("horn"/"svd"), refine, loss,
    loss_scale, fle_mm, targets_frame ("fixed"/"moving"), exclude_outliers,
    outlier_factor, as register_app's flags. Returns a LandmarkRegistration:
    moving_to_fixed (4 x 4), fre_rms_mm, residuals_mm, leave_one_out_mm,
    kept, excluded, pairs, fle_rms_mm, predicted_fre_rms_mm, targets."""
    return _ciscal.register(moving, fixed, targets, covariances,
                            moving_labels, fixed_labels, **options)


def _plot(calibration, ax=None):
    """The residual per frame, rejected, static and transit frames marked,
    the loss scale dashed (matplotlib; pivot_app --report draws the same).
    Returns the matplotlib Axes."""
    import numpy as np
    if ax is None:
        import matplotlib.pyplot as plt
        ax = plt.figure(figsize=(8, 3)).add_subplot()
    frames = calibration.frame_numbers
    residuals = calibration.residuals_mm
    ax.plot(frames, residuals, ".", markersize=3, label="frame")
    for which, style, name in ((calibration.rejected, "o", "rejected"),
                               (calibration.static, "s", "static"),
                               (calibration.transit, "D", "transit")):
        at = np.isin(frames, which)
        if at.any():
            ax.plot(frames[at], residuals[at], style, fillstyle="none",
                    label="%s (%d)" % (name, at.sum()))
    ax.axhline(calibration.loss_scale_mm, linestyle="--", linewidth=1,
               label="loss scale %.3f mm" % calibration.loss_scale_mm)
    ax.set_xlabel("frame")
    ax.set_ylabel("residual (mm)")
    ax.legend(fontsize="small")
    return ax


PivotCalibration.plot = _plot
