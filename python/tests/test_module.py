"""The module gives what pivot_app prints, on the shared recordings."""

import glob
import json
import os
import re
import subprocess

import numpy as np
import pytest

import ciscal
from conftest import app_json

TOL_MM = 1e-9
DATE = re.compile(r' Date="[0-9_]*"')


def load_matrices(folder):
    """The folder's 4x4 files with numpy alone, in name order (as the
    reader and scikit-surgery's loader take them)."""
    files = sorted(glob.glob(os.path.join(folder, "*")))
    return np.array([np.loadtxt(f) for f in files]).reshape(-1, 4, 4)


def assert_close(a, b, tol=TOL_MM):
    assert np.max(np.abs(np.asarray(a) - np.asarray(b))) <= tol, (a, b)


def test_real_recording_equals_pivot_app(real_dir, pivot_app):
    app_out = pivot_app("--format=json", "--poses=" + real_dir)
    cal = ciscal.pivot_calibration(ciscal.read_poses(real_dir))
    assert cal.report_json() == app_out
    assert cal.to_dict() == json.loads(app_out)


def test_real_recording_array_equals_pivot_app(real_dir, pivot_app):
    app = app_json(pivot_app, "--poses=" + real_dir)
    m = load_matrices(real_dir)
    assert m.shape == (1151, 4, 4)
    cal = ciscal.pivot_calibration(m)
    assert_close(cal.tip, app["tip"])
    assert_close(cal.post, app["post"])
    assert_close(cal.tip_semi_axes_95_mm, app["tip_semi_axes_95_mm"])
    assert_close(cal.post_semi_axes_95_mm, app["post_semi_axes_95_mm"])
    assert_close(cal.residuals_mm, app["frame_residuals_mm"])
    assert list(cal.rejected) == app["rejected_frames"]
    assert list(cal.static) == app["static_frames"]
    assert list(cal.transit) == app["transit_frames"]
    assert cal.loss_scale_mm == pytest.approx(app["loss_scale_mm"], abs=1e-12)
    # The covariance's semi-axes are the report's, at its quantile.
    axes = np.sqrt(app["quantile_95"] * np.linalg.eigvalsh(cal.post_covariance))
    assert_close(np.sort(axes), np.sort(app["post_semi_axes_95_mm"]), 1e-6)


def test_memory_order_and_float32(real_dir):
    m = load_matrices(real_dir)
    c = ciscal.pivot_calibration(m)
    f = ciscal.pivot_calibration(np.asfortranarray(m))
    assert_close(f.tip, c.tip, 0.0)
    assert_close(f.post, c.post, 0.0)
    # A strided view reads the same poses as its copy.
    every_other = m[::2]
    assert_close(ciscal.pivot_calibration(every_other).tip,
                 ciscal.pivot_calibration(every_other.copy()).tip, 0.0)
    # float32 rounds the matrices (about 1e-4 mm at 2 m): the estimate moves
    # by about as much, not more.
    s = ciscal.pivot_calibration(m.astype(np.float32))
    assert_close(s.tip, c.tip, 0.05)
    assert_close(s.post, c.post, 0.05)


def test_read_poses_frame_ids(real_dir):
    rec = ciscal.read_poses(real_dir)
    assert rec.matrices.shape == (1151, 4, 4)
    assert rec.matrices.dtype == np.float64
    names = sorted(os.path.splitext(f)[0] for f in os.listdir(real_dir))
    assert rec.frame_ids == names
    # The reader replaces each rotation by the nearest orthonormal one.
    assert_close(rec.matrices, load_matrices(real_dir), 1e-7)


def test_ndi_sample_equals_pivot_app(ndi_csv, pivot_app):
    app_out = pivot_app("--format=json", "--poses=" + ndi_csv,
                        "--tool=Port 2")
    rec = ciscal.read_poses(ndi_csv, tool="Port 2")
    cal = ciscal.pivot_calibration(rec)
    assert cal.report_json() == app_out
    assert cal.to_dict() == json.loads(app_out)
    # The poses alone, as an array: the same estimate.
    arr = ciscal.pivot_calibration(rec.matrices)
    app = json.loads(app_out)
    assert_close(arr.tip, app["tip"])
    assert_close(arr.post, app["post"])


def test_pa1_equals_pivot_app(pa1_root, pivot_app):
    em = pa1_root + "-empivot.txt"
    cal = ciscal.pivot_calibration(ciscal.read_pivot_recording(empivot=em))
    assert cal.report_json() == pivot_app("--format=json", "--empivot=" + em)
    body = pa1_root + "-calbody.txt"
    readings = pa1_root + "-calreadings.txt"
    corrected = ciscal.pivot_calibration(ciscal.read_pivot_recording(
        empivot=em, calbody=body, calreadings=readings))
    assert corrected.to_dict() == app_json(
        pivot_app, "--empivot=" + em, "--calbody=" + body,
        "--calreadings=" + readings)
    opt = pa1_root + "-optpivot.txt"
    optical = ciscal.pivot_calibration(ciscal.read_pivot_recording(
        optpivot=opt, calbody=body))
    assert optical.to_dict() == app_json(pivot_app, "--optpivot=" + opt,
                                         "--calbody=" + body)


@pytest.mark.parametrize("keywords,flags", [
    ({"method": "horn"}, ["--method=horn"]),
    ({"method": "ceres", "loss": "huber", "loss_scale": 2.5},
     ["--method=ceres", "--loss=huber", "--loss_scale=2.5"]),
    ({"method": "ceres", "loss": "cauchy", "loss_scale": "1.5"},
     ["--method=ceres", "--loss=cauchy", "--loss_scale=1.5"]),
    ({"seed": 7, "tracker": "polaris_vega"},
     ["--seed=7", "--tracker=polaris_vega"]),
    ({"tracker": "none", "tracker_accuracy_mm": 0.1,
      "tracker_correlation_mm": 50.0, "noise_sigma": 0.3},
     ["--tracker=none", "--tracker_accuracy_mm=0.1",
      "--tracker_correlation_mm=50", "--noise_sigma=0.3"]),
    ({"method": "plus_rule", "min_rotation_deg": 10, "min_translation_mm": 1},
     ["--method=plus_rule", "--min_rotation_deg=10",
      "--min_translation_mm=1"]),
])
def test_options_are_pivot_apps_flags(real_dir, pivot_app, keywords, flags):
    rec = ciscal.read_poses(real_dir)
    cal = ciscal.pivot_calibration(rec, **keywords)
    assert cal.to_dict() == app_json(pivot_app, "--poses=" + real_dir, *flags)


def test_tracker_accuracy_with_the_default_tracker_as_pivot_app(real_dir,
                                                                pivot_app):
    # An accuracy alone overrides the default tracker ("auto").
    rec = ciscal.read_poses(real_dir)
    cal = ciscal.pivot_calibration(rec, tracker_accuracy_mm=0.1)
    assert cal.to_dict() == app_json(pivot_app, "--poses=" + real_dir,
                                     "--tracker_accuracy_mm=0.1")
    assert cal.to_dict()["tracker_accuracy_mm"] == 0.1


def test_defaults_are_the_librarys(real_dir):
    defaults = ciscal.default_options()
    assert defaults["method"] == "robust"
    assert defaults["loss_scale"] == "auto"
    rec = ciscal.read_poses(real_dir)
    assert (ciscal.pivot_calibration(rec, **defaults).report_json() ==
            ciscal.pivot_calibration(rec).report_json())


def test_write_calibration_as_pivot_app(real_dir, pivot_app, tmp_path):
    cal = ciscal.pivot_calibration(ciscal.read_poses(real_dir))
    assert set(ciscal.calibration_formats()) >= {"plus-xml", "itk-tfm",
                                                 "matrix", "json"}
    for name in ciscal.calibration_formats():
        ours = tmp_path / ("ours-" + name)
        theirs = tmp_path / ("app-" + name)
        ciscal.write_calibration(cal, str(ours), format=name,
                                 from_frame="Tip", to_frame="Pointer")
        pivot_app("--poses=" + real_dir, "--output=" + str(theirs),
                  "--output_format=" + name, "--from_frame=Tip",
                  "--to_frame=Pointer")
        # PLUS's element carries the time it was written.
        assert (DATE.sub("", ours.read_text()) ==
                DATE.sub("", theirs.read_text())), name
    # From the extension.
    ciscal.write_calibration(cal, str(tmp_path / "tip.xml"))
    assert "<Transform" in (tmp_path / "tip.xml").read_text()


def test_write_refuses_the_input_and_bad_names(ndi_csv, tmp_path):
    cal = ciscal.pivot_calibration(ciscal.read_poses(ndi_csv, tool="Port 2"))
    with pytest.raises(ValueError):
        ciscal.write_calibration(cal, ndi_csv, format="matrix")
    with pytest.raises(ValueError):
        ciscal.write_calibration(cal, str(tmp_path / "x.unknown"))
    with pytest.raises(ValueError):
        ciscal.write_calibration(cal, str(tmp_path / "x.xml"),
                                 format="nope")
    assert not os.path.exists(tmp_path / "x.xml")


def test_report_html_is_pivot_apps_page(real_dir, pivot_app, tmp_path):
    rec = ciscal.read_poses(real_dir)
    cal = ciscal.pivot_calibration(rec)
    page = tmp_path / "r.html"
    pivot_app("--poses=" + real_dir, "--report=" + str(page))
    assert cal.report_html() == page.read_text()


def test_plot_marks_the_rejected_frames(real_dir):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    cal = ciscal.pivot_calibration(ciscal.read_poses(real_dir))
    ax = cal.plot()
    labels = [line.get_label() for line in ax.get_lines()]
    assert "rejected (%d)" % len(cal.rejected) in labels
    assert "static (%d)" % len(cal.static) in labels
    assert len(cal.frame_numbers) == len(cal.residuals_mm)
