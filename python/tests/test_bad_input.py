"""Bad input raises ValueError or TypeError and never crashes the
interpreter: each case runs in its own interpreter, so that a crash fails
the case instead of killing pytest."""

import subprocess
import sys
import textwrap

import pytest

# A pivot recording ciscal accepts, as the base of the bad ones.
PRELUDE = textwrap.dedent("""
    import numpy as np
    import ciscal
    def good(n=30):
        rng = np.random.default_rng(1)
        m = np.tile(np.eye(4), (n, 1, 1))
        for k in range(n):
            a, b = rng.uniform(-0.5, 0.5, 2)
            rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)],
                           [0, np.sin(a), np.cos(a)]])
            ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0],
                           [-np.sin(b), 0, np.cos(b)]])
            r = rx @ ry
            m[k, :3, :3] = r
            m[k, :3, 3] = np.array([5.0, 0.0, -1000.0]) - r @ [0, 0, 150.0]
            m[k, :3, 3] += rng.normal(0, 0.1, 3)
        return m
""")

CASES = {
    "wrong_shape": ("ValueError", "ciscal.pivot_calibration(np.zeros((5, 4, 3)))"),
    "two_d": ("ValueError", "ciscal.pivot_calibration(np.eye(4))"),
    "one_d": ("ValueError", "ciscal.pivot_calibration(np.zeros(16))"),
    "empty": ("ValueError", "ciscal.pivot_calibration(np.zeros((0, 4, 4)))"),
    "float16": ("TypeError", "ciscal.pivot_calibration(good().astype(np.float16))"),
    "int": ("TypeError", "ciscal.pivot_calibration(good().astype(np.int64))"),
    "object": ("TypeError", "ciscal.pivot_calibration(good().astype(object))"),
    "list": ("TypeError", "ciscal.pivot_calibration(good().tolist())"),
    "none": ("TypeError", "ciscal.pivot_calibration(None)"),
    "nan": ("ValueError", "m = good(); m[3, 1, 2] = np.nan; ciscal.pivot_calibration(m)"),
    "inf": ("ValueError", "m = good(); m[7, 0, 3] = np.inf; ciscal.pivot_calibration(m)"),
    "nan_float32": ("ValueError", "m = good().astype(np.float32); m[0, 0, 0] = np.nan; ciscal.pivot_calibration(m)"),
    "scaled": ("ValueError", "m = good(); m[2, :3, :3] *= 1.01; ciscal.pivot_calibration(m)"),
    "reflection": ("ValueError", "m = good(); m[2, :3, 0] *= -1; ciscal.pivot_calibration(m)"),
    "last_row": ("ValueError", "m = good(); m[4, 3, 0] = 0.5; ciscal.pivot_calibration(m)"),
    "static": ("ValueError", "m = np.tile(good()[0], (50, 1, 1)); ciscal.pivot_calibration(m)"),
    "too_few_frames": ("ValueError", "ciscal.pivot_calibration(good()[:2])"),
    "one_frame": ("ValueError", "ciscal.pivot_calibration(good()[:1])"),
    "little_rotation": ("ValueError", "ciscal.pivot_calibration(good(), min_rotation_deg=120)"),
    "unknown_option": ("TypeError", "ciscal.pivot_calibration(good(), methd='horn')"),
    "unknown_method": ("ValueError", "ciscal.pivot_calibration(good(), method='nope')"),
    "unknown_loss": ("ValueError", "ciscal.pivot_calibration(good(), loss='nope')"),
    "unknown_tracker": ("ValueError", "ciscal.pivot_calibration(good(), tracker='nope')"),
    "unknown_model": ("ValueError", "ciscal.pivot_calibration(good(), model='nope')"),
    "markers_on_poses": ("ValueError", "ciscal.pivot_calibration(good(), model='markers')"),
    "loss_scale_word": ("ValueError", "ciscal.pivot_calibration(good(), loss_scale='big')"),
    "loss_scale_none": ("TypeError", "ciscal.pivot_calibration(good(), loss_scale=None)"),
    "loss_scale_empty": ("ValueError", "ciscal.pivot_calibration(good(), loss_scale='')"),
    "digitize_unknown_option": ("TypeError", "ciscal.digitize(good(), posts=1, methd='x')"),
    "loss_scale_negative": ("ValueError", "ciscal.pivot_calibration(good(), loss_scale=-1.0)"),
    "noise_sigma_negative": ("ValueError", "ciscal.pivot_calibration(good(), noise_sigma=-1.0)"),
    "noise_sigma_nan": ("ValueError", "ciscal.pivot_calibration(good(), noise_sigma=float('nan'))"),
    "seed_negative": ("ValueError", "ciscal.pivot_calibration(good(), seed=-1)"),
    "seed_float": ("TypeError", "ciscal.pivot_calibration(good(), seed=1.5)"),
    "iterations_text": ("TypeError", "ciscal.pivot_calibration(good(), max_iterations='10')"),
    "iterations_zero": ("ValueError", "ciscal.pivot_calibration(good(), max_iterations=0)"),
    "iterations_huge": ("ValueError", "ciscal.pivot_calibration(good(), max_iterations=2**40)"),
    "rotation_out_of_range": ("ValueError", "ciscal.pivot_calibration(good(), min_rotation_deg=400)"),
    "method_not_str": ("TypeError", "ciscal.pivot_calibration(good(), method=3)"),
    "read_missing": ("ValueError", "ciscal.read_poses('/nonexistent/poses.csv')"),
    "read_bad_format": ("ValueError", "ciscal.read_poses('/tmp', format='nope')"),
    "read_two_sources": ("ValueError", "ciscal.read_pivot_recording(empivot='a', optpivot='b')"),
    "read_none": ("ValueError", "ciscal.read_pivot_recording()"),
    "digitize_nan": ("ValueError", "m = good(); m[5, 2, 3] = np.nan; ciscal.digitize(m)"),
    "digitize_shape": ("ValueError", "ciscal.digitize(np.zeros((10, 3, 4)))"),
    "digitize_static": ("ValueError", "ciscal.digitize(np.tile(good()[0], (50, 1, 1)))"),
    "digitize_posts_mismatch": ("ValueError", "ciscal.digitize(good(), posts=3)"),
    "register_nan": ("ValueError", "p = np.random.default_rng(0).normal(size=(6, 3)); q = p.copy(); q[1, 1] = np.nan; ciscal.register(p, q)"),
    "register_shape": ("ValueError", "ciscal.register(np.zeros((6, 2)), np.zeros((6, 2)))"),
    "register_collinear": ("ValueError", "p = np.outer(np.arange(6.0), [1, 2, 3]); ciscal.register(p, p)"),
    "register_labels": ("ValueError", "p = np.random.default_rng(0).normal(size=(6, 3)); ciscal.register(p, p, moving_labels=['a'], fixed_labels=['a'])"),
    "register_list": ("TypeError", "ciscal.register([[0, 0, 0]] * 4, [[0, 0, 0]] * 4)"),
    "register_missing": ("ValueError", "ciscal.register('/nonexistent.csv', '/nonexistent.fcsv')"),
    "sksurgery_nan": ("ValueError", "from ciscal.sksurgery import pivot_calibration as p; m = good(); m[0, 0, 3] = np.nan; p(m)"),
    "sksurgery_ransac_nan": ("ValueError", "from ciscal.sksurgery import pivot_calibration as p; m = good(); m[0, 0, 3] = np.nan; p(m, {'method': 'ransac'})"),
    "sksurgery_sphere_2": ("ValueError", "from ciscal.sksurgery import pivot_calibration as p; p(good()[:2], {'method': 'sphere_fitting'})"),
}


def run_case(code):
    script = PRELUDE + textwrap.dedent(f"""
        try:
            {code}
        except (ValueError, TypeError) as error:
            print(type(error).__name__ + ": " + str(error))
        else:
            print("no error")
    """)
    return subprocess.run([sys.executable, "-c", script], capture_output=True,
                          text=True, timeout=120, check=False)


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input_raises(name):
    expected, code = CASES[name]
    done = run_case(code)
    assert done.returncode == 0, (f"crashed: exit {done.returncode}\n"
                                  f"{done.stderr}")
    out = done.stdout.strip()
    assert out.startswith(expected + ": "), out
    # One line, the library's message, as pivot_app prints it.
    assert "\n" not in out and len(out) > len(expected) + 2


def test_the_good_recording_is_good():
    done = run_case("print(ciscal.pivot_calibration(good()).tip)")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith("no error")
