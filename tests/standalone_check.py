"""The repository stands alone: no tracked file may point to notes kept outside it.

Usage: /usr/bin/python3 tests/standalone_check.py SOURCE_DIR

Scans every file `git -C SOURCE_DIR ls-files` lists (this script excepted) for the strings
below, case-insensitively. What the project needs from such notes belongs in doc/ (the
three-bar benchmark in doc/three_bar.md, the face couplings in doc/theory.md, the command line
and the files written in doc/outputs.md). Prints every offending file:line and exits 1, or
prints the summary and exits 0. Binary files and files missing from the work tree are skipped.
"""
import os
import subprocess
import sys

FORBIDDEN = ['../shared', 'shared/benchmark', 'shared/design', 'design.md', 'thesis_notes']


def tracked_files(source):
    p = subprocess.run(['git', '-C', source, 'ls-files', '-z'],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 0:
        sys.exit('standalone_check: git ls-files failed in ' + source + ': ' +
                 p.stderr.decode(errors='replace').strip())
    return [f for f in p.stdout.decode().split('\0') if f]


def main():
    if len(sys.argv) != 2:
        sys.exit('usage: standalone_check.py SOURCE_DIR')
    source = os.path.abspath(sys.argv[1])
    this = os.path.realpath(os.path.abspath(__file__))
    needles = [n.lower() for n in FORBIDDEN]

    passed, failed, skipped, hits = 0, 0, 0, []
    for name in tracked_files(source):
        path = os.path.join(source, name)
        if os.path.realpath(path) == this or name == 'tests/standalone_check.py':
            continue
        if os.path.islink(path) or not os.path.isfile(path):
            skipped += 1
            continue
        with open(path, 'rb') as f:
            data = f.read()
        if b'\0' in data:
            skipped += 1
            continue
        file_hits = []
        for number, line in enumerate(data.decode('utf-8', errors='replace').splitlines(), 1):
            low = line.lower()
            found = [n for n in needles if n in low]
            if found:
                file_hits.append(f'{name}:{number}: [{", ".join(found)}] {line.strip()}')
        if file_hits:
            failed += 1
            hits += file_hits
        else:
            passed += 1

    for h in hits:
        print(h)
    print(f'{passed} passed, {failed} failed ({skipped} binary or missing files skipped; '
          f'forbidden: {", ".join(FORBIDDEN)})')
    sys.exit(1 if failed else 0)


if __name__ == '__main__':
    main()
