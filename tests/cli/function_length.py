#!/usr/bin/python3
"""Fails if a function in the given C++ files is longer than LIMIT lines (issue 18: the commands in
src/apps are read -> run -> print -> write pieces, each small).

usage: function_length.py LIMIT FILE.cpp|DIR...   (a folder: its *.cpp)

A brace-matching counter: comments, string and character literals (raw strings too) are blanked
first; a '{' opens a function body when the text before it (back to the previous ';', '{' or '}')
ends in a parameter list ')' followed at most by const/noexcept/override/a trailing return type,
and is not an if/for/while/switch/catch. A function's length runs from the line of its '{' to the
line of its '}'; lambdas and local blocks count towards the function that holds them.
"""
import glob
import os
import re
import sys


def blank(src):
    out, i, n = [], 0, len(src)
    while i < n:
        if src.startswith('//', i):
            j = src.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i))
        elif src.startswith('/*', i):
            j = src.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', src[i:j]))
        elif re.match(r'R"[^(\s]*\(', src[i:i + 20]) and (i == 0 or not (src[i - 1].isalnum() or src[i - 1] == '_')):
            d = re.match(r'R"([^(\s]*)\(', src[i:]).group(1)
            end = ')' + d + '"'
            j = src.find(end, i)
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r'[^\n]', ' ', src[i:j]))
        elif src[i] in '"\'' and not (src[i] == "'" and i > 0 and src[i - 1].isalnum()):  # 1'000 digit separators
            q, j = src[i], i + 1
            while j < n and src[j] != q:
                j += 2 if src[j] == '\\' else 1
            j += 1
            out.append(q + re.sub(r'[^\n]', ' ', src[i + 1:j - 1]) + q)
        else:
            out.append(src[i])
            j = i + 1
        i = j
    return ''.join(out)


HEAD_END = re.compile(r'\)\s*(const|noexcept|override|final|mutable|->\s*[\w:<>,&*\s]+)*\s*$')
CONTROL = re.compile(r'\b(if|for|while|switch|catch)\s*\(')


def functions(path):
    s = blank(open(path, encoding='utf-8').read())
    stack, found = [], []
    for k, ch in enumerate(s):
        if ch == '{':
            pre = s[max(0, k - 600):k]
            m = re.search(r'[;{}]', pre[::-1])
            head = (pre[len(pre) - m.start():] if m else pre).strip()
            is_fn = bool(HEAD_END.search(head)) and not CONTROL.search(head)
            stack.append((k, is_fn, head))
        elif ch == '}' and stack:
            start, is_fn, head = stack.pop()
            if is_fn and not any(f for _, f, _ in stack):
                first, last = s.count('\n', 0, start) + 1, s.count('\n', 0, k) + 1
                names = re.findall(r'([~\w:]+)\s*\(', head)
                found.append((last - first + 1, first, names[0] if names else head[:40]))
    return found


def main():
    limit, files = int(sys.argv[1]), []
    for a in sys.argv[2:]:
        files += sorted(glob.glob(os.path.join(a, '*.cpp'))) if os.path.isdir(a) else [a]
    count, long_ones = 0, []
    for f in files:
        for length, line, name in functions(f):
            count += 1
            if length > limit:
                long_ones.append(f'{f}:{line}: {name} is {length} lines (limit {limit})')
    for x in long_ones:
        print(x)
    if count < len(files):  # every file holds a function: a counter that finds none is broken
        print(f'only {count} functions found in {len(files)} files: the counter is broken')
        return 1
    print(f'{count} functions in {len(files)} files, {len(long_ones)} over {limit} lines')
    return 1 if long_ones else 0


if __name__ == '__main__':
    sys.exit(main())
