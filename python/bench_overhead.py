#!/usr/bin/env python3
"""Per-call overhead of the Python module over the C++ call, on the shared
real recording (1151 frames): ciscal.pivot_calibration(M) against
CalibratePivot on the same poses timed inside the module
(_ciscal._time_cpp_calibration), fastest of REPEATS calls each.

  PYTHONPATH=build/python /usr/bin/python3 python/bench_overhead.py [REPEATS]
"""

import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# This folder holds the package's sources, without the extension: import
# the built package from PYTHONPATH instead.
if sys.path and os.path.abspath(sys.path[0]) == HERE:
    del sys.path[0]

import ciscal  # noqa: E402
from ciscal import _ciscal  # noqa: E402


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    pa1 = os.environ.get("CISCAL_DATA_DIR") or os.path.join(
        HERE, "..", "..", "shared", "data", "pa1")
    real = os.path.join(pa1, "..", "real", "sksurgery-pivot-1151")
    matrices = ciscal.read_poses(real).matrices
    # Interleave the two so that load from other processes hits both alike.
    cpp, python = [], []
    for _ in range(repeats):
        cpp.append(_ciscal._time_cpp_calibration(matrices, 1))
        start = time.perf_counter()
        ciscal.pivot_calibration(matrices)
        python.append(time.perf_counter() - start)
    cpp_ms, py_ms = 1e3 * min(cpp), 1e3 * min(python)
    cpp_med = 1e3 * sorted(cpp)[len(cpp) // 2]
    py_med = 1e3 * sorted(python)[len(python) // 2]
    print(f"frames {matrices.shape[0]}, {repeats} calls each, "
          f"load {os.getloadavg()[0]:.1f}")
    print(f"C++ CalibratePivot        min {cpp_ms:.3f} ms, "
          f"median {cpp_med:.3f} ms")
    print(f"ciscal.pivot_calibration  min {py_ms:.3f} ms, "
          f"median {py_med:.3f} ms")
    print(f"overhead                  min {100 * (py_ms / cpp_ms - 1):+.1f}%, "
          f"median {100 * (py_med / cpp_med - 1):+.1f}%")


if __name__ == "__main__":
    main()
