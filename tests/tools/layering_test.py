#!/usr/bin/env python3
"""Module boundaries (docs/design.md, "Modules"): every file of a module includes only
tippick headers of the modules it depends on, and only the third-party libraries its
row names. Prints each violation as FILE:LINE: what; exit 0 when there is none.

Usage: layering_test.py SOURCE_DIR
"""

import os
import re
import sys

# module -> (tippick modules it may include, third-party include prefixes it may use)
MODULES = {
    "geometry": (set(), {"Eigen", "CGAL", "clipper.hpp"}),
    "mechanics": ({"geometry"}, {"Eigen", "CGAL"}),
    "kinematics": ({"geometry"}, {"Eigen"}),
    "planning": ({"geometry", "mechanics", "kinematics"}, {"Eigen", "CGAL", "ompl", "fcl", "boost"}),
    "trajectory": ({"geometry", "mechanics", "kinematics", "planning"}, {"Eigen"}),
    "simulation": ({"geometry", "mechanics", "kinematics", "planning", "trajectory"},
                   {"Eigen", "mujoco", "nlohmann"}),
    "hardware": ({"geometry", "mechanics", "kinematics", "planning", "trajectory", "simulation"}, {"Eigen"}),
    "io": ({"geometry", "mechanics", "kinematics", "planning", "trajectory", "simulation", "hardware"},
           {"Eigen", "yaml-cpp", "nlohmann"}),
}
# Headers of the C and C++ standard libraries (and POSIX) have no folder or a known one.
STANDARD = re.compile(r"^(sys/|[a-z_0-9]+(\.h)?$)")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def module_of_header(path):
    """The tippick module a quoted include names, or None for a top-level header."""
    parts = path.split("/")
    if parts[0] == "tippick" and len(parts) > 2:
        return parts[1]
    if parts[0] in MODULES and len(parts) > 1:
        return parts[0]  # a private header, "planning/quasistatic.h"
    return None


def check_file(path, module, violations):
    own, third = MODULES[module]
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, target = m.groups()
            dep = module_of_header(target)
            if dep is not None:
                if dep != module and dep not in own:
                    violations.append("%s:%d: %s includes %s (module %s)" % (path, number, module, target, dep))
                continue
            if kind == '"':
                continue  # a header beside the file, or a top-level tippick header
            if STANDARD.match(target):
                continue
            prefix = target.split("/")[0]
            if prefix not in third:
                violations.append("%s:%d: %s includes <%s>, not among its libraries" % (path, number, module, target))


def main():
    source = sys.argv[1]
    violations = []
    files = 0
    for module in MODULES:
        for root in (os.path.join(source, "src", module), os.path.join(source, "include", "tippick", module)):
            if not os.path.isdir(root):
                continue
            for dirpath, _, names in os.walk(root):
                for name in sorted(names):
                    if name.endswith((".cc", ".h")):
                        check_file(os.path.join(dirpath, name), module, violations)
                        files += 1
    for v in violations:
        print(v)
    print("layering: %d files, %d violations" % (files, len(violations)))
    return 1 if violations or files == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
