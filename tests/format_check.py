"""Every C++ file of the project is as .clang-format says (scripts/format.sh applies it).

Usage: /usr/bin/python3 tests/format_check.py SOURCE_DIR [CLANG_FORMAT]

Runs `clang-format --dry-run -Werror` on every tracked .h and .cc under include/, source/ and
tests/ (`git ls-files`; without git, every such file there). CLANG_FORMAT is the program (CMake
finds it: clang-format, else clang-format-NN); without it, `clang-format` on the PATH. Debian
12's clang-format is version 14, so .clang-format uses only options that version reads (a key
it does not know fails the test). Prints each file that is not clean with its first offending
line and column and exits 1, or prints the summary and exits 0.
"""
import os
import shutil
import subprocess
import sys

FOLDERS = ('include', 'source', 'tests')
SUFFIXES = ('.h', '.cc')


def cpp_files(source):
    p = subprocess.run(['git', '-C', source, 'ls-files', '-z', '--', *FOLDERS],
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    if p.returncode == 0:
        names = [f for f in p.stdout.decode().split('\0') if f]
    else:
        names = []
        for folder in FOLDERS:
            for dirpath, _, files in os.walk(os.path.join(source, folder)):
                names += [os.path.relpath(os.path.join(dirpath, f), source) for f in files]
    return sorted(n for n in names
                  if n.endswith(SUFFIXES) and os.path.isfile(os.path.join(source, n)))


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit('usage: format_check.py SOURCE_DIR [CLANG_FORMAT]')
    source = os.path.abspath(sys.argv[1])
    given = sys.argv[2] if len(sys.argv) == 3 else ''
    program = shutil.which(given) if given and not given.endswith('-NOTFOUND') else None
    program = program or shutil.which('clang-format')
    if program is None:
        sys.exit('format_check: clang-format not found: install the Debian package clang-format '
                 '(scripts/setup.sh does), then configure again')
    version = subprocess.run([program, '--version'], stdout=subprocess.PIPE,
                             universal_newlines=True).stdout.strip()

    files = cpp_files(source)
    # A few files per clang-format process (one process per file is slow on a busy machine);
    # each file that is not clean reports "FILE:LINE:COL: error: code should be
    # clang-formatted": keep the first such place per file. Run from SOURCE_DIR so that
    # clang-format finds the project's .clang-format.
    first_error = {}
    failures, unchecked = [], 0
    for k in range(0, len(files), 40):
        chunk = files[k:k + 40]
        p = subprocess.run([program, '--dry-run', '-Werror', *chunk], cwd=source,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True)
        if p.returncode == 0:
            continue
        found = False
        for line in p.stderr.splitlines():
            if ': error: ' not in line:
                continue
            where = line.split(': error: ')[0]
            name = where.split(':')[0]
            if name in chunk:
                first_error.setdefault(name, where)
                found = True
        if not found:
            failures.append(p.stderr.strip()[:1000])
            unchecked += len(chunk)
    unclean = [first_error[name] for name in files if name in first_error]

    for where in unclean:
        print(f'{where}: not formatted as .clang-format says')
    for failure in failures:
        print(f'clang-format failed (is .clang-format readable by {version}?):\n{failure}')
    print(f'{len(files) - len(unclean) - unchecked} of {len(files)} files clean ({version})')
    if unclean:
        print(f'{len(unclean)} files are not formatted as .clang-format says: run '
              f'scripts/format.sh (clang-format -i) and commit the result')
    sys.exit(1 if unclean or failures else 0)


if __name__ == '__main__':
    main()
