#!/usr/bin/env python3
"""pivot_app --report as a browser shows it.

First the flag's refusals on the repository's small recording (data/poses):
with --pivots, over the input, over --output, into a missing folder; none
writes anything. Then writes the HTML report of the shared real recording, renders it and a blank
page with headless Chromium, and checks the report's screenshot is not
blank: many colours, the plots' fills present, and far more ink than the
blank page. Exits 77 (ctest's SKIP_RETURN_CODE) without the recording or
Chromium. Standard library only: the PNG is decoded here.
"""

import argparse
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SKIP = 77


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    at, idat, header = 8, [], None
    while at < len(data):
        (length,) = struct.unpack(">I", data[at:at + 4])
        kind = data[at + 4:at + 8]
        body = data[at + 8:at + 8 + length]
        at += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError("%s: PNG depth %d colour type %d interlace %d not "
                         "read here" % (path, depth, colour, interlace))
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    previous = bytearray(stride)
    rows = []
    for y in range(height):
        start = y * (stride + 1)
        kind = raw[start]
        line = bytearray(raw[start + 1:start + 1 + stride])
        if kind == 1:  # Sub
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 0xFF
        elif kind == 2:  # Up
            line = bytearray((a + b) & 0xFF for a, b in zip(line, previous))
        elif kind == 3:  # Average
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 0xFF
        elif kind == 4:  # Paeth
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = previous[i]
                c = previous[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 0xFF
        elif kind != 0:
            raise ValueError("%s: bad PNG filter %d" % (path, kind))
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, channels)])
        previous = line
    return width, height, rows


def screenshot(chromium, html, png, size, profile):
    command = [chromium, "--headless", "--no-sandbox", "--disable-gpu",
               "--hide-scrollbars", "--user-data-dir=" + profile,
               "--screenshot=" + png, "--window-size=" + size,
               "file://" + os.path.abspath(html)]
    result = subprocess.run(command, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, timeout=240)
    if result.returncode != 0 or not os.path.exists(png):
        sys.exit("chromium failed (%d): %s" %
                 (result.returncode, result.stdout.decode(errors="replace")))


def near(pixel, colour, tolerance=6):
    return all(abs(p - c) <= tolerance for p, c in zip(pixel, colour))


def check_refusals(pivot_app, poses, work_dir):
    """The refusals of --report: exit 1 with the reason, no file written."""
    os.makedirs(work_dir, exist_ok=True)
    page = os.path.join(work_dir, "small.html")
    other = os.path.join(work_dir, "small.xml")
    for path in (page, other):
        if os.path.exists(path):
            os.remove(path)
    with open(poses, "rb") as f:
        recording = f.read()
    cases = [
        (["--pivots=auto", "--report=" + page], "--report is the report of "
         "one pivot"),
        (["--report=" + poses], "refusing to overwrite it"),
        (["--output=" + other, "--report=" + other], "name the same file"),
        (["--report=" + os.path.join(work_dir, "missing", "x.html")],
         "no folder"),
    ]
    for flags, reason in cases:
        run = subprocess.run([pivot_app, "--poses=" + poses] + flags,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             timeout=120)
        error = run.stderr.decode(errors="replace")
        if run.returncode != 1 or reason not in error:
            sys.exit("pivot_app %s: exit %d, %r (expected exit 1 with %r)" %
                     (" ".join(flags), run.returncode, error, reason))
    with open(poses, "rb") as f:
        if f.read() != recording:
            sys.exit("the input was changed")
    for path in (page, other):
        if os.path.exists(path):
            sys.exit(path + " was written by a refused run")
    run = subprocess.run([pivot_app, "--poses=" + poses, "--report=" + page],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         timeout=120)
    with open(page, encoding="utf-8") as f:
        if run.returncode != 0 or not f.read().startswith("<!DOCTYPE html>"):
            sys.exit("no report of " + poses)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--pivot_app", required=True)
    parser.add_argument("--small_recording", required=True)
    parser.add_argument("--recording", required=True)
    parser.add_argument("--work_dir", required=True)
    parser.add_argument("--window_size", default="900,1800")
    args = parser.parse_args()
    check_refusals(args.pivot_app, args.small_recording, args.work_dir)
    if not os.path.isdir(args.recording):
        print("SKIP: no shared real recording at " + args.recording)
        return SKIP
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: no chromium")
        return SKIP
    os.makedirs(args.work_dir, exist_ok=True)
    html = os.path.join(args.work_dir, "report.html")
    if os.path.exists(html):
        os.remove(html)
    run = subprocess.run([args.pivot_app, "--poses=" + args.recording,
                          "--report=" + html], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, timeout=240)
    if run.returncode != 0:
        sys.exit("pivot_app failed: " + run.stderr.decode(errors="replace"))
    if "report written to" not in run.stderr.decode():
        sys.exit("pivot_app did not say it wrote the report")
    with open(html, encoding="utf-8") as f:
        page = f.read()
    if not page.startswith("<!DOCTYPE html>") or page.count("<svg") < 4:
        sys.exit("not the report page: " + page[:200])

    blank = os.path.join(args.work_dir, "blank.html")
    with open(blank, "w", encoding="utf-8") as f:
        f.write("<!DOCTYPE html><html><body style=\"background:#fff\">"
                "</body></html>\n")
    with tempfile.TemporaryDirectory() as profile:
        report_png = os.path.join(args.work_dir, "report.png")
        blank_png = os.path.join(args.work_dir, "blank.png")
        for png in (report_png, blank_png):
            if os.path.exists(png):
                os.remove(png)
        screenshot(chromium, html, report_png, args.window_size, profile)
        screenshot(chromium, blank, blank_png, args.window_size, profile)

    width, height, rows = read_png(report_png)
    expected = tuple(int(n) for n in args.window_size.split(","))
    if (width, height) != expected:
        sys.exit("screenshot is %dx%d, not %dx%d" % ((width, height) +
                                                     expected))
    _, _, blank_rows = read_png(blank_png)
    blank_colours = {p for row in blank_rows for p in row}
    colours = {}
    for row in rows:
        for p in row:
            colours[p] = colours.get(p, 0) + 1
    white = (255, 255, 255)
    ink = width * height - colours.get(white, 0)
    blank_ink = sum(1 for row in blank_rows for p in row if p != white)
    # The bars and dots (#2b6cb0), the rejected rings (#d62728) and the
    # verdict's border (green, amber or red).
    blue = sum(n for p, n in colours.items() if near(p, (0x2b, 0x6c, 0xb0)))
    red = sum(n for p, n in colours.items() if near(p, (0xd6, 0x27, 0x28)))
    verdict = sum(n for p, n in colours.items()
                  if any(near(p, c) for c in ((0x2f, 0x85, 0x5a),
                                              (0xd6, 0x9e, 0x2e),
                                              (0xc5, 0x30, 0x30))))
    print("report %dx%d: %d colours, %.1f%% ink, blue %d, red %d, verdict "
          "%d px; blank page: %d colours, %d ink px" %
          (width, height, len(colours), 100.0 * ink / (width * height), blue,
           red, verdict, len(blank_colours), blank_ink))
    failures = []
    if len(blank_colours) > 2 or blank_ink > 0.001 * width * height:
        failures.append("the blank page is not blank: the reader is wrong")
    if len(colours) < 50:
        failures.append("only %d colours" % len(colours))
    if ink < 0.03 * width * height:
        failures.append("only %.2f%% of the pixels are not white" %
                        (100.0 * ink / (width * height)))
    if blue < 500:
        failures.append("the plots' blue is missing (%d px)" % blue)
    if 'class="rejected"' in page and red < 20:
        failures.append("no rejected frame or hint drawn in red (%d px)" % red)
    if verdict < 150:
        failures.append("the verdict's border is missing (%d px)" % verdict)
    if failures:
        sys.exit("; ".join(failures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
