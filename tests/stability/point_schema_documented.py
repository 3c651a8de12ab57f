#!/usr/bin/python3
"""docs/output.md holds the Point schema's tables as the schema generates them
(tests/stability/point_schema_doc.cpp): each block between `<!-- point-schema:NAME begin -->` and
`<!-- point-schema:NAME end -->` equals `point_schema_doc NAME`. A column added, renamed or
redescribed in src/stability/point_schema.cpp without the docs fails here.

usage: point_schema_documented.py <point_schema_doc> <docs/output.md> [--write]
  --write: put the generated blocks into the file (the generator of the docs' tables)
"""
import difflib
import re
import subprocess
import sys

BLOCKS = ["dispersion-h5", "dispersion-csv"]


def main():
    generator, path = sys.argv[1:3]
    write = "--write" in sys.argv[3:]
    text = open(path).read()
    failed = []
    for name in BLOCKS:
        want = subprocess.run([generator, name], capture_output=True, text=True, check=True).stdout
        pattern = re.compile(r"(<!-- point-schema:%s begin -->\n)(.*?)(<!-- point-schema:%s end -->)" % (name, name), re.S)
        m = pattern.search(text)
        assert m, f"{path}: no block <!-- point-schema:{name} begin --> ... <!-- point-schema:{name} end -->"
        if m.group(2) == want:
            continue
        if write:
            text = text[: m.start(2)] + want + text[m.end(2) :]
            continue
        diff = difflib.unified_diff(m.group(2).splitlines(), want.splitlines(), "docs", "schema", lineterm="")
        failed.append(f"block {name} differs from the schema:\n" + "\n".join(diff))
    if write:
        open(path, "w").write(text)
        print(f"wrote {len(BLOCKS)} blocks into {path}")
        return
    assert not failed, "\n".join(failed) + f"\nregenerate: {sys.argv[0]} {generator} {path} --write"
    print(f"{len(BLOCKS)} blocks of {path} match the Point schema")
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
