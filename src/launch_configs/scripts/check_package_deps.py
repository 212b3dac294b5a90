#!/usr/bin/env python3
"""Checks that every package of the workspace declares, in its package.xml, each package whose headers it
includes: `#include <pkg/...>` (or "pkg/...") of another workspace package or of an installed ROS package,
and the system libraries with a known include prefix (Eigen, PCL, OctoMap, yaml-cpp, urdfdom, Bullet, ...).

A source under test/ may satisfy an include with a <test_depend>; every other source needs <depend>,
<build_depend> or <build_export_depend>. One JUnit test case per package (for colcon test-result):

  check_package_deps.py SRC_DIR [--xunit FILE] [--doc docs/architecture.md]
  check_package_deps.py SRC_DIR --graph     # prints the graph of the workspace's package.xml dependencies

With --doc it also checks that the graph between the doc's `<!-- package-graph -->` and
`<!-- /package-graph -->` markers is the one the package.xml files give (one more test case).
"""
import argparse
import os
import re
import sys
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape

SOURCE_EXT = (".h", ".hpp", ".cpp", ".cc")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
# Include prefixes whose package name differs from the prefix (rosdep keys as package.xml spells them).
ALIASES = {
    "ros": "roscpp",
    "Eigen": "eigen",
    "eigen3": "eigen",
    "urdf_model": "urdfdom",
    "urdf_parser": "urdfdom",
    "urdf_world": "urdfdom",
    "yaml-cpp": "yaml-cpp",
    "pcl": "libpcl-all-dev",
    "octomap": "octomap",
    "embree3": "embree",
    "nlohmann": "nlohmann-json3-dev",
    "gtest": "gtest",
    "gmock": "gtest",
    "benchmark": "benchmark",
    "eiquadprog": "eiquadprog",
    "BulletCollision": "bullet",
    "BulletDynamics": "bullet",
    "LinearMath": "bullet",
    "btBulletDynamicsCommon.h": "bullet",
    "btBulletCollisionCommon.h": "bullet",
    "nlopt.h": "nlopt",
    "nlopt.hpp": "nlopt",
}
# Packages that provide several keys: declaring any one of them covers the include.
EQUIVALENT = {
    "nlohmann-json3-dev": {"nlohmann-json3-dev", "nlohmann-json"},
    "libpcl-all-dev": {"libpcl-all-dev", "pcl", "libpcl-dev"},
    "benchmark": {"benchmark", "libbenchmark-dev"},
    "eiquadprog": {"eiquadprog"},
}
DEP_TAGS = {"depend", "build_depend", "build_export_depend"}
TEST_TAGS = DEP_TAGS | {"test_depend"}


def installed_ros_packages():
    names = set()
    for root in ("/usr/share",):
        try:
            for d in os.listdir(root):
                if os.path.isfile(os.path.join(root, d, "package.xml")):
                    names.add(d)
        except OSError:
            pass
    return names


def workspace_packages(src):
    pkgs = {}
    for dirpath, dirnames, filenames in os.walk(src):
        if "package.xml" in filenames:
            name = ET.parse(os.path.join(dirpath, "package.xml")).getroot().findtext("name").strip()
            pkgs[name] = dirpath
            dirnames[:] = []  # a package does not nest another
    return pkgs


def declared(package_xml):
    root = ET.parse(package_xml).getroot()
    deps, tests = set(), set()
    for el in root:
        if el.tag in DEP_TAGS:
            deps.add(el.text.strip())
        if el.tag in TEST_TAGS:
            tests.add(el.text.strip())
    return deps, tests


def package_graph(pkgs):
    """Lines 'pkg → dep, dep' of each workspace package's build/run dependencies on other workspace
    packages (test dependencies left out), the packages in dependency order."""
    deps = {}
    for name, path in pkgs.items():
        d, _ = declared(os.path.join(path, "package.xml"))
        deps[name] = sorted(x for x in d if x in pkgs and x != name)
    order, seen = [], set()

    def visit(n):
        if n in seen:
            return
        seen.add(n)
        for d in deps[n]:
            visit(d)
        order.append(n)

    for n in sorted(pkgs):
        visit(n)
    return [f"{n} → {', '.join(deps[n]) if deps[n] else '(none)'}" for n in order]


def doc_graph(doc):
    text = open(doc).read()
    m = re.search(r"<!-- package-graph -->\s*```[a-z]*\n(.*?)```\s*<!-- /package-graph -->", text, re.S)
    return None if m is None else [l.strip() for l in m.group(1).strip().splitlines()]


def provider(include, known):
    top = include.split("/", 1)[0]
    if top in ALIASES:
        return ALIASES[top]
    if "/" in include and top in known:
        return top
    return None


def check_package(name, path, known):
    deps, tests = declared(os.path.join(path, "package.xml"))
    problems = []
    for dirpath, _, filenames in os.walk(path):
        for f in sorted(filenames):
            if not f.endswith(SOURCE_EXT):
                continue
            file = os.path.join(dirpath, f)
            rel = os.path.relpath(file, path)
            is_test = rel.split(os.sep)[0] == "test"
            allowed = tests if is_test else deps
            with open(file, errors="replace") as fh:
                text = fh.read()
            for inc in INCLUDE.findall(text):
                pkg = provider(inc, known)
                if pkg is None or pkg == name:
                    continue
                if not (EQUIVALENT.get(pkg, {pkg}) & allowed):
                    kind = "<test_depend> or <depend>" if is_test else "<depend>"
                    problems.append(f"{rel}: #include <{inc}> needs {kind}{pkg}</...> in package.xml")
    return sorted(set(problems))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("src")
    ap.add_argument("--xunit")
    ap.add_argument("--doc")
    ap.add_argument("--graph", action="store_true")
    args = ap.parse_args()
    pkgs = workspace_packages(args.src)
    if args.graph:
        print("\n".join(package_graph(pkgs)))
        return 0
    known = installed_ros_packages() | set(pkgs)
    results = {name: check_package(name, path, known) for name, path in sorted(pkgs.items())}
    if args.doc:
        want, have = package_graph(pkgs), doc_graph(args.doc)
        if have is None:
            results["architecture_graph"] = [f"{args.doc}: no package-graph block"]
        else:
            results["architecture_graph"] = [
                f"{args.doc}: the package graph differs from package.xml; it should read:\n" + "\n".join(want)
            ] if have != want else []
    failures = sum(1 for p in results.values() if p)
    for name, problems in results.items():
        print(f"{name}: {'OK' if not problems else f'{len(problems)} undeclared'}")
        for p in problems:
            print(f"  {p}")
    if args.xunit:
        os.makedirs(os.path.dirname(os.path.abspath(args.xunit)), exist_ok=True)
        with open(args.xunit, "w") as out:
            out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
            out.write(f'<testsuite name="package_deps" tests="{len(results)}" failures="{failures}" errors="0">\n')
            for name, problems in results.items():
                out.write(f'  <testcase classname="package_deps" name="{escape(name)}">\n')
                if problems:
                    msg = escape("\n".join(problems), {'"': "&quot;"})
                    out.write(f'    <failure message="undeclared dependencies">{msg}</failure>\n')
                out.write("  </testcase>\n")
            out.write("</testsuite>\n")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
