"""A drop-in for scikit-surgery's pivot calibration.

    from ciscal.sksurgery import pivot_calibration
    pointer_offset, pivot_point, residual_error = pivot_calibration(matrices)

has the signature and return value of
sksurgerycalibration.algorithms.pivot.pivot_calibration: pointer_offset (the
tip in the tool frame) and pivot_point (the post in the tracker frame) as
3 x 1 arrays (length-3 for "sphere_fitting", as scikit-surgery returns them),
residual_error the RMS over the 3N coordinates of F_k tip - post.

configuration["method"]:
  "aos" (default)   ciscal's algebraic one-step method (method="horn")
  "ransac"          scikit-surgery's RANSAC (number_iterations=10,
                    error_threshold=4, consensus_threshold=0.25); samples come
                    from a seeded generator ("seed", default 1), not Python's
                    random module, so they differ from a scikit-surgery run
  "sphere_fitting"  ciscal's sphere fit of the tool origins (a linear least
                    squares sphere, where scikit-surgery minimises the
                    geometric distance), then the tip as the post seen from
                    the tool, averaged over frames
  "robust"          ciscal's default (pivot_calibration(matrices)); the
                    residual is over the frames it kept
The matrices go through ciscal's checks (finite, rigid within 1e-3, enough
rotation and translation): a recording ciscal refuses raises ValueError.
As ciscal's readers do, each rotation is replaced by the nearest orthonormal
one; scikit-surgery uses the matrices as given. On the 1151-frame recording
(rotations orthonormal to about 1e-8) that moves the AOS tip by 8e-7 mm.
"""

import numpy as np

from ciscal import _ciscal


def _residual_error(residuals_mm, frames=None):
    """scikit-surgery's residual: the RMS over the 3N coordinates of
    F_k tip - post, from ciscal's per-frame |F_k tip - post|."""
    r = np.asarray(residuals_mm)
    if frames is not None:
        r = r[frames]
    return float(np.sqrt(np.mean(r * r) / 3.0))


def pivot_calibration(tracking_matrices, configuration=None):
    """Pivot calibration of an N x 4 x 4 array of tracking matrices; returns
    (pointer_offset, pivot_point, residual_error). Raises TypeError when
    tracking_matrices is not a numpy array, ValueError on a bad shape, an
    unknown method or a recording ciscal refuses."""
    if not isinstance(tracking_matrices, np.ndarray):
        raise TypeError("tracking_matrices is not a numpy array'")
    if tracking_matrices.ndim != 3:
        raise ValueError("tracking_matrices should be an Nx4x4 array")
    if not tracking_matrices.shape[1] == 4:
        raise ValueError("tracking_matrices should have 4 rows per matrix")
    if not tracking_matrices.shape[2] == 4:
        raise ValueError("tracking_matrices should have 4 columns per matrix")
    config = {} if configuration is None else dict(configuration)
    method = config.get("method", "aos")
    if method == "aos":
        result = _ciscal.pivot_calibration(tracking_matrices, method="horn")
        tip, post = result.tip, result.post
        residual = _residual_error(result.residuals_mm)
    elif method == "ransac":
        if config.get("early_exit", False):
            raise ValueError("ciscal's scikit-surgery RANSAC has no early_exit")
        tip, post, inliers, residuals = _ciscal._sksurgery_ransac(
            tracking_matrices,
            iterations=int(config.get("number_iterations", 10)),
            threshold_mm=float(config.get("error_threshold", 4)),
            consensus_fraction=float(config.get("consensus_threshold", 0.25)),
            seed=int(config.get("seed", 1)))
        residual = _residual_error(residuals, inliers)
    elif method == "sphere_fitting":
        if config.get("init_parameters") is not None:
            raise ValueError("ciscal's sphere fit is linear: it takes no "
                             "init_parameters")
        tip, post, residuals = _ciscal._origin_sphere(tracking_matrices)
        return tip, post, _residual_error(residuals)
    elif method == "robust":
        result = _ciscal.pivot_calibration(tracking_matrices)
        tip, post = result.tip, result.post
        kept = np.setdiff1d(np.arange(tracking_matrices.shape[0]),
                            result.rejected)
        residual = _residual_error(result.residuals_mm, kept)
    else:
        raise ValueError("method key set to unknown method; " + str(method))
    return tip.reshape(3, 1), post.reshape(3, 1), residual
