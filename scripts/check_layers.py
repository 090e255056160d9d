#!/usr/bin/env python3
"""Checks every #include of the tree against the layer table.

The table is the one in docs/architecture.md whose header names the columns
"layer", "folder" and "may use": a file in a layer's folder may include
headers of its own layer and of the layers its row lists ("solvers" stands
for every solvers/* layer). Includes whose first path component is no
layer's folder (system headers, a test's own "test_support.h") are not
checked. Prints one line per offending include and exits 1 if there is any.

  check_layers.py [ROOT]        check the tree at ROOT (default: this repo)
  check_layers.py --self-test   plant an upward include in a copy of the
                                table's tree and fail unless it is caught
"""
import os
import re
import shutil
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCES = ('.h', '.cc')


def read_table(root):
    lines = open(os.path.join(root, 'docs', 'architecture.md')).read().split('\n')
    layers = []  # (name, folder, allowed names), in table order
    header = None
    for line in lines:
        if not line.startswith('|'):
            if layers:
                break  # the end of the first such table
            header = None
            continue
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        if header is None:
            if 'layer' in cells and 'folder' in cells and 'may use' in cells:
                header = cells
            continue
        if set(''.join(cells)) <= set('-: '):
            continue
        row = dict(zip(header, cells))
        folder = row['folder'].strip('`').rstrip('/')
        allowed = {a.strip().strip('`') for a in row['may use'].split(',')}
        layers.append((row['layer'].strip('`'), folder, allowed))
    if not layers:
        sys.exit('check_layers: no layer table (layer | folder | ... | may use)'
                 ' in docs/architecture.md')
    return layers


def layer_of(path, layers):
    """The layer whose folder is the longest prefix of `path`, or None."""
    best = None
    for name, folder, allowed in layers:
        if path == folder or path.startswith(folder + '/'):
            if best is None or len(folder) > len(best[1]):
                best = (name, folder, allowed)
    return best


def may_use(user, used):
    name, _, allowed = user
    return (used == name or used in allowed or
            (used.startswith('solvers/') and 'solvers' in allowed))


def check(root):
    layers = read_table(root)
    problems = []
    for _, folder, _ in layers:
        for directory, _, files in os.walk(os.path.join(root, folder)):
            for f in sorted(files):
                if not f.endswith(SOURCES):
                    continue
                path = os.path.relpath(os.path.join(directory, f), root)
                user = layer_of(path, layers)
                if user is None or user[1] != folder:
                    continue  # a deeper layer's file: checked as that layer
                for number, line in enumerate(open(os.path.join(root, path)), 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    used = layer_of(m.group(1), layers)
                    if used is not None and not may_use(user, used[0]):
                        problems.append('%s:%d: layer %s includes "%s" of layer '
                                        '%s (docs/architecture.md: %s may use %s)'
                                        % (path, number, user[0], m.group(1),
                                           used[0], user[0],
                                           ', '.join(sorted(user[2]))))
    return problems


def self_test(root):
    """A copy of the tree with core including a solver must fail."""
    layers = read_table(root)
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, 'docs'))
        shutil.copy(os.path.join(root, 'docs', 'architecture.md'),
                    os.path.join(tmp, 'docs'))
        for _, folder, _ in layers:
            os.makedirs(os.path.join(tmp, folder), exist_ok=True)
        planted = os.path.join(tmp, 'ciscal', 'core', 'planted.h')
        with open(planted, 'w') as f:
            f.write('#include "ciscal/core/point_cloud.h"\n'
                    '#include "ciscal/solvers/pivot/pivot_types.h"\n')
        problems = check(tmp)
    if len(problems) != 1 or 'planted.h:2' not in problems[0]:
        print('check_layers: the planted upward include was not caught: %r'
              % problems)
        return 1
    print('check_layers: the planted upward include is caught:\n  ' + problems[0])
    return 0


def main():
    args = sys.argv[1:]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if args == ['--self-test']:
        return self_test(root)
    if args:
        root = args[0]
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        return 1
    print('check_layers: %d layers, every include follows the table'
          % len(read_table(root)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
