"""Generate doc/parameters.md from `flexmbd --print-parameters` (the declarations are the
truth), or with --check fail when the committed file is not current."""
import subprocess
import sys

flexmbd, target = sys.argv[1], sys.argv[2]
check = '--check' in sys.argv
listing = subprocess.run([flexmbd, '--print-parameters'], capture_output=True, text=True,
                         check=True).stdout
text = ('# Input parameters\n\n'
        'Generated from the declarations by `scripts/make_parameters_doc.py build/flexmbd '
        'doc/parameters.md`; do not edit by hand (a test checks it is current).\n\n'
        'A .prm file sets entries with `set Entry = value` inside `subsection Name ... end`. '
        'Bodies, amplitudes, boundary conditions, loads, probes and stations are named in the '
        'top-level lists and each gets its own subsection, e.g. `set Bodies = P, Q, L` and '
        '`subsection Body P`; below they appear once, under the name NAME. Any entry can be '
        'overridden on the command line: `--set "Time integration/End time=0.05"`. '
        'Units are the model\'s own consistent system (the examples use mm, t, s).\n\n'
        '```\n' + listing + '```\n')
if check:
    current = open(target).read() if __import__('os').path.exists(target) else ''
    if current != text:
        print(f'{target} is not current: run scripts/make_parameters_doc.py {flexmbd} {target}')
        sys.exit(1)
    print(f'{target} is current')
else:
    open(target, 'w').write(text)
