#!/usr/bin/env python3
"""The layering of core/, checked: each core/<module> file includes only its own module and the
modules it depends on (transitively) as core/CMakeLists.txt declares them with lcnp_module(NAME DEPS
…), and nothing under core/ includes ui/, web/, app/, bench/ or tests/.

  check_layers.py [ROOT]     check the tree at ROOT (default: this script's repository); exit 1 on a
                             violation, each printed as FILE:LINE: reason
  check_layers.py --self-test  plant violations in a temporary tree and check that they are caught
"""
import os
import re
import shutil
import sys
import tempfile

MODULE_RE = re.compile(r"lcnp_module\(\s*(\w+)((?:\s+[^)\s]+)*)\s*\)")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
FACES = ("ui", "web", "app", "bench", "tests")
SOURCE_ENDINGS = (".h", ".hpp", ".cpp", ".cc", ".inl")


def declared_modules(cmake_text):
    """{module: set of modules it names in DEPS} from lcnp_module(...) calls."""
    text = re.sub(r"#.*", "", cmake_text)
    mods = {}
    for m in MODULE_RE.finditer(text):
        words = m.group(2).split()
        deps = words[words.index("DEPS") + 1:] if "DEPS" in words else []
        mods[m.group(1)] = {d[len("lcnp_"):] for d in deps if d.startswith("lcnp_")}
    return mods


def closure(mods):
    """{module: every module it may include, itself included}."""
    out = {}
    for name in mods:
        seen, todo = {name}, [name]
        while todo:
            for d in mods.get(todo.pop(), ()):
                if d not in seen:
                    seen.add(d)
                    todo.append(d)
        out[name] = seen
    return out


def check(root):
    """The violations under root/core, as 'path:line: reason' strings."""
    core = os.path.join(root, "core")
    with open(os.path.join(core, "CMakeLists.txt"), encoding="utf-8") as f:
        mods = declared_modules(f.read())
    allowed = closure(mods)
    problems = []
    for dirpath, _, files in os.walk(core):
        rel_dir = os.path.relpath(dirpath, core)
        module = rel_dir.split(os.sep)[0]
        for name in sorted(files):
            if not name.endswith(SOURCE_ENDINGS):
                continue
            path = os.path.join(dirpath, name)
            shown = os.path.relpath(path, root)
            if rel_dir == "." or module not in mods:
                problems.append(f"{shown}:1: in no module declared in core/CMakeLists.txt")
                continue
            with open(path, encoding="utf-8", errors="replace") as f:
                for n, line in enumerate(f, 1):
                    m = INCLUDE_RE.match(line)
                    if not m:
                        continue
                    inc = m.group(1)
                    if not inc.startswith(tuple(p + "/" for p in ("core",) + FACES)):
                        # a path relative to the file (same folder or ../other) counts as that folder's
                        local = os.path.normpath(os.path.join(dirpath, inc))
                        if not os.path.exists(local):
                            continue  # a system or third-party header
                        inc = os.path.relpath(local, root).replace(os.sep, "/")
                    top, _, rest = inc.partition("/")
                    if top in FACES:
                        problems.append(f"{shown}:{n}: core/ includes {top}/ ({inc})")
                    elif top == "core":
                        target = rest.split("/")[0]
                        if target not in mods:
                            problems.append(f"{shown}:{n}: includes {inc}, in no declared module")
                        elif target not in allowed[module]:
                            problems.append(f"{shown}:{n}: {module} includes {target} ({inc}), "
                                            f"which it does not depend on in core/CMakeLists.txt")
    return problems


def self_test():
    """A small tree that is clean, then each planted violation must be reported."""
    made = []

    def tree(files):
        d = tempfile.mkdtemp(prefix="lcnp-layers-")
        made.append(d)
        for rel, text in files.items():
            p = os.path.join(d, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w", encoding="utf-8") as f:
                f.write(text)
        return d

    clean = {
        "core/CMakeLists.txt": "lcnp_module(base DEPS Eigen3::Eigen)\nlcnp_module(mid DEPS lcnp_base)\n"
                               "# lcnp_module(ghost DEPS lcnp_top)\nlcnp_module(top DEPS lcnp_mid)\n",
        "core/base/a.h": "#pragma once\n#include <vector>\n",
        "core/mid/b.h": '#include "core/base/a.h"\n#include "local.h"\n',
        "core/mid/local.h": "#pragma once\n",
        "core/top/c.cpp": '#include "core/base/a.h"  // transitive through mid\n#include "core/mid/b.h"\n',
    }
    failures = []
    got = check(tree(clean))
    if got:
        failures.append(f"clean tree reported {got}")
    planted = {
        "upward include": ("core/base/bad.h", '#include "core/mid/b.h"\n', "base includes mid"),
        "face include": ("core/top/bad.cpp", '#include "ui/studio.h"\n', "core/ includes ui/"),
        "web include": ("core/mid/bad.cpp", '#include <web/api.h>\n', "core/ includes web/"),
        "relative upward": ("core/base/rel.h", '#include "../top/x.h"\n', "base includes top"),
        "undeclared module": ("core/ghost/g.h", "#pragma once\n", "in no module declared"),
    }
    for what, (rel, text, expect) in planted.items():
        files = dict(clean)
        files[rel] = text
        if what == "relative upward":
            files["core/top/x.h"] = "#pragma once\n"
        got = check(tree(files))
        if not any(expect in p and rel in p for p in got):
            failures.append(f"{what}: expected '{expect}' at {rel}, got {got}")
    for d in made:
        shutil.rmtree(d, ignore_errors=True)
    for f in failures:
        print("self-test FAILED:", f)
    if not failures:
        print(f"self-test passed: a clean tree and {len(planted)} planted violations")
    return 1 if failures else 0


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} include(s) break the layering of core/ (see core/CMakeLists.txt)")
        return 1
    print("core/ follows core/CMakeLists.txt: no upward or outward include")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
