#!/usr/bin/python3
"""Checks the house's size rules on src/ and apps/: no source file over 600
lines and no function over 80, a table of data (such as the generated UAPs)
excepted; and a unit test file for every core source file.

  tools/check_sizes.py [SOURCE_DIR] [--list]

Function extents come from Universal Ctags (Debian's universal-ctags), which
gives each definition's first and last line; a function's length counts both
and everything between, comments and lambdas included. Prints one line per
problem (file:line: what) and exits 1 if there is any; --list prints every
function over 60 lines too, longest first, for whoever splits next.
"""
import os
import subprocess
import sys

MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 80

# Tables of data, not code: generated from the ASTERIX specifications.
TABLES = ('src/io/asterix_uap_tables.inc',)


def sources(root):
    """The tracked sources (every file under the folders, outside a git checkout)."""
    git = subprocess.run(['git', '-C', root, 'ls-files', 'src', 'apps', 'include'],
                         capture_output=True, text=True)
    if git.returncode == 0:
        paths = git.stdout.split()
    else:
        paths = [os.path.relpath(os.path.join(base, n), root)
                 for top in ('src', 'apps', 'include')
                 for base, _, names in os.walk(os.path.join(root, top)) for n in names]
    return sorted(p for p in paths if p.endswith(('.cpp', '.hpp', '.inc')) and p not in TABLES)


def ctags_program():
    for name in ('ctags-universal', 'universal-ctags', 'ctags'):
        for d in os.environ.get('PATH', '').split(os.pathsep):
            p = os.path.join(d, name)
            if os.access(p, os.X_OK):
                return p
    sys.exit('check_sizes: Universal Ctags not found (apt-get install universal-ctags)')


def functions(root, paths):
    """(path, name, first line, last line) of every function definition."""
    cmd = [ctags_program(), '--fields=+ne', '--kinds-c++=f', '--language-force=c++',
           '-o', '-'] + paths
    out = subprocess.run(cmd, cwd=root, check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        parts = line.split('\t')
        fields = dict(p.split(':', 1) for p in parts[3:] if ':' in p)
        if 'line' in fields and 'end' in fields:
            scope = fields.get('class') or fields.get('struct') or ''
            name = (scope.split('::')[-1] + '::' if scope else '') + parts[0]
            yield parts[1], name, int(fields['line']), int(fields['end'])


def main(argv):
    args = [a for a in argv[1:] if not a.startswith('--')]
    root = os.path.abspath(args[0] if args else os.path.join(os.path.dirname(__file__), '..'))
    listing = '--list' in argv
    paths = sources(root)
    problems = []
    for p in paths:
        with open(os.path.join(root, p), encoding='utf-8') as f:
            n = sum(1 for _ in f)
        if n > MAX_FILE_LINES:
            problems.append(f'{p}:1: {n} lines (the limit is {MAX_FILE_LINES})')
    long_ones = []
    for path, name, first, last in functions(root, paths):
        length = last - first + 1
        if length > MAX_FUNCTION_LINES:
            problems.append(f'{path}:{first}: {name} is {length} lines '
                            f'(the limit is {MAX_FUNCTION_LINES})')
        if length > 60:
            long_ones.append((length, f'{path}:{first}', name))
    for p in paths:
        if p.startswith('src/core/') and p.endswith('.cpp'):
            test = 'tests/unit/' + os.path.basename(p)[:-4] + '_test.cpp'
            if not os.path.exists(os.path.join(root, test)):
                problems.append(f'{p}:1: no unit test file {test}')
    if listing:
        for length, where, name in sorted(long_ones, reverse=True):
            print(f'{length:5d} {where} {name}')
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
