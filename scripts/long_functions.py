"""Functions over 80 lines in the .cpp files outside engine/lattice/ (the kernels may stay long),
tests/ and bench/, counted from the line of the opening brace to the closing one (issue 39: at
most five). Prints each with its length; exits 1 when there are more than the limit.
    python3 scripts/long_functions.py [LIMIT]      (run from the repository's root)"""
import glob
import re
import sys

LIMIT = int(sys.argv[1]) if len(sys.argv) > 1 else 5
SIGNATURE = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>&*, ]+)?\s*\{\s*$")
long_ones = []
for path in sorted(glob.glob("**/*.cpp", recursive=True)):
    if path.startswith(("engine/lattice/", "tests/", "bench/", "build")):
        continue
    lines = open(path, errors="replace").read().split("\n")
    depth, start, scopes = 0, None, []
    for i, line in enumerate(lines):
        code = re.sub(r'"(\\.|[^"\\])*"', '""', re.sub(r"//.*", "", line))
        opens, closes = code.count("{"), code.count("}")
        if start is None and opens > closes and re.match(r'^(namespace\b|extern "C")', code.strip()):
            scopes.append(depth)
            depth += opens - closes
            continue
        if (start is None and depth == len(scopes) and opens > 0 and SIGNATURE.search(code)
                and not re.match(r"^\s*(if|for|while|switch|else|do)\b", code)):
            start, at = i, depth
        depth += opens - closes
        if start is not None and depth == at:
            if i - start + 1 > 80:
                long_ones.append((i - start + 1, path, start + 1, lines[start].strip()[:70]))
            start = None
        while scopes and depth <= scopes[-1]:
            scopes.pop()
for n, path, line, text in sorted(long_ones, reverse=True):
    print(f"{n:4d} {path}:{line} {text}")
print(f"{len(long_ones)} functions over 80 lines (limit {LIMIT})")
sys.exit(1 if len(long_ones) > LIMIT else 0)
