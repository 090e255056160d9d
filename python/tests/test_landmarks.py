"""ciscal.digitize and ciscal.register against pivot_app --pivots and
register_app on the repository's synthetic sessions (data/)."""

import json
import os

import numpy as np
import pytest

import ciscal


def test_digitize_equals_pivot_app(repo_data, pivot_app):
    csv = os.path.join(repo_data, "multipivot", "pivot.csv")
    app_out = pivot_app("--format=json", "--poses=" + csv, "--pivots=4",
                        "--frame_rate_hz=30")
    result = ciscal.digitize(ciscal.read_poses(csv), posts=4,
                             frame_rate_hz=30)
    assert result.report_json() == app_out
    app = json.loads(app_out)
    assert result.to_dict() == app
    assert result.posts.shape == (4, 3)
    truth = json.load(open(os.path.join(repo_data, "multipivot",
                                        "pivot-truth.json")))
    assert np.linalg.norm(result.tip - np.array(truth["tip"])) < 1.0
    # The poses alone, as an array: the same tip.
    arr = ciscal.digitize(ciscal.read_poses(csv).matrices, posts="auto",
                          frame_rate_hz=30)
    assert np.max(np.abs(arr.tip - result.tip)) <= 1e-9


def test_digitize_known_tip_and_refusals(repo_data, pivot_app):
    csv = os.path.join(repo_data, "multipivot", "pivot.csv")
    rec = ciscal.read_poses(csv)
    tip = ciscal.digitize(rec, posts=4, frame_rate_hz=30).tip
    known = ciscal.digitize(rec, tip=tuple(tip), frame_rate_hz=30)
    assert known.to_dict() == json.loads(pivot_app(
        "--format=json", "--poses=" + csv, "--frame_rate_hz=30",
        "--tip=%.17g,%.17g,%.17g" % tuple(tip)))
    with pytest.raises(ValueError):
        ciscal.digitize(rec, posts=3, frame_rate_hz=30)
    with pytest.raises(ValueError):
        ciscal.digitize(rec, posts=0)
    with pytest.raises(ValueError):
        ciscal.digitize(rec, method="horn")
    with pytest.raises(ValueError):
        ciscal.digitize(rec, tip=(1.0, float("nan"), 2.0))
    with pytest.raises(TypeError):
        ciscal.digitize(rec, gate=2.0)


def test_register_equals_register_app(repo_data, register_app):
    d = os.path.join(repo_data, "landmarks")
    moving, fixed = os.path.join(d, "tracker.csv"), os.path.join(d,
                                                                 "model.mrk.json")
    targets = os.path.join(d, "targets.csv")
    app = json.loads(register_app("--format=json", "--moving=" + moving,
                                  "--fixed=" + fixed, "--targets=" + targets,
                                  "--exclude_outliers"))
    r = ciscal.register(moving, fixed, targets=targets, exclude_outliers=True)
    assert r.moving_to_fixed.tolist() == app["moving_to_fixed"]
    assert r.fre_rms_mm == app["fre_rms_mm"]
    assert r.residuals_mm.tolist() == app["residuals_mm"]
    assert r.leave_one_out_mm == app["leave_one_out_mm"]
    assert [r.pairs[k][2] for k in r.excluded] == app["excluded"]
    assert r.fle_rms_mm == app["fle_rms_mm"]
    assert [t["tre_rms_mm"] for t in r.targets] == [
        t["tre_rms_mm"] for t in app["targets"]]


def kabsch(moving, fixed):
    """Least-squares rigid transform by SVD, with numpy alone."""
    mc, fc = moving.mean(axis=0), fixed.mean(axis=0)
    u, _, vt = np.linalg.svd((moving - mc).T @ (fixed - fc))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return r, fc - r @ mc


def test_register_arrays_against_numpy():
    rng = np.random.default_rng(5)
    fixed = rng.uniform(-80, 80, (8, 3))
    angle = 0.7
    rot = np.array([[np.cos(angle), -np.sin(angle), 0],
                    [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    moving = (fixed - [10, 20, 30]) @ rot + rng.normal(0, 0.3, (8, 3))
    r = ciscal.register(moving, fixed)
    rot_np, t_np = kabsch(moving, fixed)
    assert np.max(np.abs(r.moving_to_fixed[:3, :3] - rot_np)) <= 1e-9
    assert np.max(np.abs(r.moving_to_fixed[:3, 3] - t_np)) <= 1e-9
    residuals = np.linalg.norm(moving @ rot_np.T + t_np - fixed, axis=1)
    assert np.max(np.abs(r.residuals_mm - residuals)) <= 1e-9
    assert abs(r.fre_rms_mm - np.sqrt(np.mean(residuals ** 2))) <= 1e-9
    # Leave-one-out: each pair's residual under the fit of the others.
    for k in range(8):
        keep = np.arange(8) != k
        rk, tk = kabsch(moving[keep], fixed[keep])
        loo = np.linalg.norm(rk @ moving[k] + tk - fixed[k])
        assert abs(r.leave_one_out_mm[k] - loo) <= 1e-9
    with pytest.raises(ValueError):
        ciscal.register(moving[:2], fixed[:2])
    with pytest.raises(ValueError):
        ciscal.register(moving, fixed[:7])
    with pytest.raises(TypeError):
        ciscal.register(moving.astype(np.int32), fixed)
    with pytest.raises(ValueError):
        ciscal.register(moving, fixed, loss="huber")
