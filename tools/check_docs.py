#!/usr/bin/python3
"""Checks the README and docs/: every relative link (and #anchor) resolves, and
no text names a tracker issue by number.

  tools/check_docs.py [SOURCE_DIR]

Prints one line per problem (file:line: what) and exits 1 if there is any.
Anchors follow GitHub's heading slugs: lower case, punctuation dropped except
'-' and '_', spaces to '-', a repeated slug gets -1, -2, ...
"""
import os
import re
import sys

LINK = re.compile(r'!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^()\s]+)(?:\s+"[^"]*")?\)')
ISSUE = re.compile(r"\b[Ii]ssues? +#?\d+|\b[Ii]ssue's\b|\(issues? +\d+|\bthe issue\b")


def markdown_files(root):
    files = [os.path.join(root, 'README.md')]
    for base, _, names in os.walk(os.path.join(root, 'docs')):
        files += [os.path.join(base, n) for n in sorted(names) if n.endswith('.md')]
    return files


def prose_lines(path):
    """(line number, text) of the lines outside fenced code blocks."""
    fenced = False
    with open(path, encoding='utf-8') as f:
        for n, line in enumerate(f, 1):
            if line.lstrip().startswith('```'):
                fenced = not fenced
                continue
            if not fenced:
                yield n, line


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r'[^\w\- ]', '', s)
    return s.replace(' ', '-')


_anchors = {}


def anchors(path):
    if path not in _anchors:
        seen = {}
        out = set()
        for _, line in prose_lines(path):
            m = re.match(r'#{1,6} +(.*?)\s*#*\s*$', line)
            if not m:
                continue
            base = slug(m.group(1))
            k = seen.get(base, 0)
            out.add(base if k == 0 else f'{base}-{k}')
            seen[base] = k + 1
        _anchors[path] = out
    return _anchors[path]


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..'))
    problems = []
    for path in markdown_files(root):
        rel = os.path.relpath(path, root)
        for n, line in prose_lines(path):
            for m in ISSUE.finditer(line):
                problems.append(f'{rel}:{n}: names a tracker issue ("{m.group(0)}"): name the capability instead')
            # inline code spans are not links
            text = re.sub(r'`[^`]*`', '', line)
            for m in LINK.finditer(text):
                target = m.group(1)
                if re.match(r'[a-z][a-z0-9+.-]*:', target):
                    continue  # http:, https:, mailto:
                file_part, _, anchor = target.partition('#')
                dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
                if not os.path.exists(dest):
                    problems.append(f'{rel}:{n}: broken link {target}')
                    continue
                if anchor:
                    if os.path.isdir(dest) or not dest.endswith('.md'):
                        problems.append(f'{rel}:{n}: anchor on a non-markdown target {target}')
                    elif anchor not in anchors(dest):
                        problems.append(f'{rel}:{n}: no heading for #{anchor} in {os.path.relpath(dest, root)}')
    for p in problems:
        print(p)
    checked = len(markdown_files(root))
    print(f'check_docs: {checked} files, {len(problems)} problem(s)')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
