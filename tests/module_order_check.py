"""The module order of doc/architecture.md is the include graph's: a module includes only itself
and the modules listed above it.

Usage: /usr/bin/python3 tests/module_order_check.py SOURCE_DIR [--order base,solvers,...]

Reads the first column of the `| module | what it owns |` table of doc/architecture.md (the
modules, top to bottom; the other columns are prose and are not read), then every
`#include <flexmbd/MODULE/...>` of include/flexmbd/MODULE/**/*.h and source/MODULE/**/*.cc.
Fails, naming the file, the include and the two modules, when a module includes one listed
below it; also when a folder of include/flexmbd/ or source/ is not in the table, or the table
lists a module with neither. --order checks the given order instead of the table's (to try an
order before writing it into the document).
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]flexmbd/([A-Za-z0-9_]+)/([^>"]+)[>"]')


def table_modules(architecture):
    """The first column of the first table whose header row is | module | ... |, in order."""
    with open(architecture, encoding='utf-8') as f:
        lines = f.read().splitlines()
    for k, line in enumerate(lines):
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        if not line.lstrip().startswith('|') or not cells or cells[0].lower() != 'module':
            continue
        modules = []
        for row in lines[k + 1:]:
            if not row.lstrip().startswith('|'):
                break
            first = row.strip().strip('|').split('|')[0].strip()
            if set(first) <= set('-: '):  # the |---|---| line
                continue
            modules.append(first.strip('`* '))
        return modules
    sys.exit('module_order_check: no "| module | what it owns |" table in ' + architecture)


def module_files(source):
    """(module, path relative to SOURCE_DIR) of every header and source of a module."""
    found = []
    for top, suffix in ((os.path.join('include', 'flexmbd'), '.h'), ('source', '.cc')):
        root = os.path.join(source, top)
        if not os.path.isdir(root):
            continue
        for module in sorted(os.listdir(root)):
            folder = os.path.join(root, module)
            if not os.path.isdir(folder):
                continue
            for dirpath, _, names in sorted(os.walk(folder)):
                for name in sorted(names):
                    if name.endswith(suffix):
                        found.append((module, os.path.relpath(os.path.join(dirpath, name), source)))
    return found


def main():
    args = sys.argv[1:]
    order = None
    if '--order' in args:
        k = args.index('--order')
        if k + 1 >= len(args):
            sys.exit('usage: module_order_check.py SOURCE_DIR [--order a,b,...]')
        order = [m.strip() for m in args[k + 1].split(',') if m.strip()]
        del args[k:k + 2]
    if len(args) != 1:
        sys.exit('usage: module_order_check.py SOURCE_DIR [--order a,b,...]')
    source = os.path.abspath(args[0])
    what = 'the order given'
    if order is None:
        order = table_modules(os.path.join(source, 'doc', 'architecture.md'))
        what = 'the module table of doc/architecture.md'
    rank = {m: k for k, m in enumerate(order)}

    problems = []
    files = module_files(source)
    in_code = sorted({m for m, _ in files})
    for m in in_code:
        if m not in rank:
            problems.append(f'module {m} (include/flexmbd/{m}/, source/{m}/) is not in {what}')
    for m in order:
        if m not in in_code:
            problems.append(f'{what} lists module {m}, which has no include/flexmbd/{m}/ '
                            f'or source/{m}/ files')

    n_includes = 0
    for module, path in files:
        with open(os.path.join(source, path), encoding='utf-8', errors='replace') as f:
            for number, line in enumerate(f, 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                n_includes += 1
                used = match.group(1)
                if module in rank and used in rank and rank[used] > rank[module]:
                    problems.append(
                        f'{path}:{number}: #include <flexmbd/{used}/{match.group(2)}>: module '
                        f'{module} includes module {used}, which {what} lists below it')
                elif used not in rank and used not in in_code:
                    problems.append(f'{path}:{number}: #include <flexmbd/{used}/...>: no module '
                                    f'{used}')

    for p in problems:
        print(p)
    print(f'{len(files)} files, {n_includes} flexmbd includes checked against {what} '
          f'({", ".join(order)}): {len(problems)} problems')
    if problems:
        print('A module may include only itself and the modules listed above it: move the code, '
              'or (when the include graph is right) the module\'s row in the table.')
    sys.exit(1 if problems else 0)


if __name__ == '__main__':
    main()
