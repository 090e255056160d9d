"""The scikit-surgery drop-in: an independent AOS, and scikit-surgery's own
expected values on the recording its tests use (1151 frames)."""

import glob
import os

import numpy as np
import pytest

import ciscal
from ciscal.sksurgery import pivot_calibration


def load_matrices(folder):
    files = sorted(glob.glob(os.path.join(folder, "*")))
    return np.array([np.loadtxt(f) for f in files]).reshape(-1, 4, 4)


def numpy_aos(m):
    """Least squares on [R_k  -I] [tip; post] = -p_k; the RMS over the 3N
    coordinates of the residual."""
    n = m.shape[0]
    a = np.zeros((3 * n, 6))
    a[:, 0:3] = m[:, 0:3, 0:3].reshape(3 * n, 3)
    a[:, 3:6] = np.tile(-np.eye(3), (n, 1))
    b = -m[:, 0:3, 3].reshape(3 * n)
    x = np.linalg.lstsq(a, b, rcond=None)[0]
    r = a @ x - b
    return x[0:3], x[3:6], np.sqrt(np.mean(r * r))


def orthonormalised(m):
    """Each rotation replaced by the nearest orthonormal one (U V^T), as
    ciscal's pose checks do."""
    out = m.copy()
    u, _, vt = np.linalg.svd(m[:, 0:3, 0:3])
    out[:, 0:3, 0:3] = u @ vt
    return out


@pytest.fixture
def matrices(real_dir):
    return load_matrices(real_dir)


def test_aos_equals_numpy(matrices):
    tip, post, rms = numpy_aos(orthonormalised(matrices))
    offset, point, residual = pivot_calibration(matrices, {"method": "aos"})
    assert offset.shape == (3, 1) and point.shape == (3, 1)
    assert np.max(np.abs(offset[:, 0] - tip)) <= 1e-9
    assert np.max(np.abs(point[:, 0] - post)) <= 1e-9
    assert abs(residual - rms) <= 1e-9
    # On the matrices as given (scikit-surgery's input): the files'
    # rotations are orthonormal to about 1e-8, which moves the tip by 1e-6.
    tip, post, rms = numpy_aos(matrices)
    assert np.max(np.abs(offset[:, 0] - tip)) <= 1e-5
    assert np.max(np.abs(point[:, 0] - post)) <= 1e-5
    assert abs(residual - rms) <= 1e-6
    # No configuration is AOS too, as in scikit-surgery.
    default = pivot_calibration(matrices)
    assert np.array_equal(default[0], offset)


def test_aos_on_a_synthetic_pivot():
    rng = np.random.default_rng(3)
    tip_true = np.array([10.0, -5.0, 150.0])
    post_true = np.array([100.0, 50.0, -900.0])
    m = np.tile(np.eye(4), (40, 1, 1))
    for k in range(40):
        q = rng.normal(size=4)
        q[0] = abs(q[0]) + 3.0  # rotations within ~40 degrees
        w, x, y, z = q / np.linalg.norm(q)
        r = np.array([
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        m[k, 0:3, 0:3] = r
        m[k, 0:3, 3] = post_true - r @ tip_true + rng.normal(0, 0.2, 3)
    tip, post, rms = numpy_aos(m)  # exact rotations
    offset, point, residual = pivot_calibration(m, {"method": "aos"})
    assert np.max(np.abs(offset[:, 0] - tip)) <= 1e-9
    assert np.max(np.abs(point[:, 0] - post)) <= 1e-9
    assert abs(residual - rms) <= 1e-9
    assert np.linalg.norm(offset[:, 0] - tip_true) < 2.0


# tests/algorithms/test_pivot.py (test_return_value) of
# scikit-surgerycalibration expects these on its tests/data/PivotCalibration.
# On the shared copy of that recording the drop-in and the numpy AOS above
# both give residual 1.838, tip (-14.476, 395.143, -7.558), post (-805.285,
# -85.448, -2112.066): 0.5 mm from the documented values, so the files
# differ from the ones those values came from. Strict: it reports when they
# agree.
@pytest.mark.xfail(strict=True, reason="the shared recording does not give "
                   "scikit-surgery's documented AOS values (see above)")
def test_scikit_surgerys_expected_values(matrices):
    offset, point, residual = pivot_calibration(matrices, {"method": "aos"})
    assert [round(v, 3) for v in offset[:, 0]] == [-14.473, 394.634, -7.407]
    assert [round(v, 3) for v in point[:, 0]] == [-804.742, -85.474,
                                                  -2112.131]
    assert round(residual, 3) == 1.761


def test_ransac(matrices):
    _, _, aos_residual = pivot_calibration(matrices)
    offset, point, residual = pivot_calibration(matrices, {"method": "ransac"})
    assert offset.shape == (3, 1) and point.shape == (3, 1)
    # As scikit-surgery's test asserts: the inliers fit better.
    assert residual < aos_residual
    again = pivot_calibration(matrices, {"method": "ransac"})
    assert np.array_equal(again[0], offset)  # seeded
    with pytest.raises(ValueError):
        pivot_calibration(matrices, {"method": "ransac",
                                     "consensus_threshold": 1.0})
    with pytest.raises(ValueError):
        pivot_calibration(matrices, {"method": "ransac",
                                     "number_iterations": 0})
    with pytest.raises(ValueError):
        pivot_calibration(matrices, {"method": "ransac",
                                     "error_threshold": -1.0})


def numpy_origin_sphere(m):
    """The linear sphere fit 2 x_k . c + d = |x_k|^2 of the tool origins
    (relative to their mean), then the tip as the mean of R_k^T (c - p_k)."""
    p = m[:, 0:3, 3]
    mean = p.mean(axis=0)
    x = p - mean
    a = np.hstack([2 * x, np.ones((len(x), 1))])
    c = np.linalg.lstsq(a, np.sum(x * x, axis=1), rcond=None)[0][0:3] + mean
    tips = np.einsum("kji,kj->ki", m[:, 0:3, 0:3], c - p)
    return tips.mean(axis=0), c


def test_sphere_fitting(matrices):
    offset, point, residual = pivot_calibration(
        matrices, {"method": "sphere_fitting"})
    assert offset.shape == (3,) and point.shape == (3,)
    tip, post = numpy_origin_sphere(orthonormalised(matrices))
    assert np.max(np.abs(point - post)) <= 1e-6
    assert np.max(np.abs(offset - tip)) <= 1e-6
    # AOS minimises this residual: the sphere's cannot be lower.
    assert residual >= numpy_aos(matrices)[2]


def test_robust(matrices):
    offset, point, residual = pivot_calibration(matrices, {"method": "robust"})
    cal = ciscal.pivot_calibration(matrices)
    assert np.array_equal(offset[:, 0], cal.tip)
    assert np.array_equal(point[:, 0], cal.post)
    _, _, aos_residual = pivot_calibration(matrices)
    assert residual < aos_residual


def test_scikit_surgerys_errors():
    with pytest.raises(TypeError):
        pivot_calibration(None)
    with pytest.raises(ValueError):
        pivot_calibration(np.arange(2, 14, dtype=float).reshape((1, 4, 3)))
    with pytest.raises(ValueError):
        pivot_calibration(np.arange(2, 14, dtype=float).reshape((1, 3, 4)))
    with pytest.raises(ValueError):
        pivot_calibration(np.tile(np.eye(4), (5, 1, 1)), {"method": "x"})
