#!/usr/bin/python3
"""Every option a command reads (its `-help`, generated from the options registry) is documented in
docs/*.md: by its full name (`-prefix_key`) or, in a prefix table, by its key (`key` / `_key`).
A new option without documentation fails here; so does a command missing from `stripes --help`.

usage: options_documented.py <stripes> <docs folder>
"""
import glob
import re
import subprocess
import sys


def main():
    stripes, folder = sys.argv[1:3]
    docs = "\n".join(open(f).read() for f in sorted(glob.glob(folder + "/*.md")))
    top = subprocess.run([stripes, "--help"], capture_output=True, text=True, check=True).stdout
    block = top.split("commands:", 1)[1].split("\n\n", 1)[0]
    commands = [re.split(r"\s{2,}", line.strip())[0] for line in block.strip().splitlines()]
    assert len(commands) >= 10, commands
    missing, seen = [], 0
    for c in commands:
        text = subprocess.run([stripes, *c.split(), "-help"], capture_output=True, text=True, check=True).stdout
        names = re.findall(r"^  (-\w+) <", text, re.M)
        assert names, f"`stripes {c} -help` lists no options"
        for name in names:
            seen += 1
            key = name.split("_", 1)[1] if "_" in name else name[1:]
            if f"`{name}" in docs or re.search(r"`_?" + re.escape(key) + r"`", docs):
                continue
            missing.append(f"{name} (stripes {c})")
    assert not missing, "options not documented in docs/*.md:\n  " + "\n  ".join(sorted(set(missing)))
    print(f"{seen} options of {len(commands)} commands, each documented")
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
