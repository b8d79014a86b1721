"""Spatial rigid-body dynamics of the multibody solver: a free 10 x 20 x 400 mm bar (three
distinct principal moments) thrown with omega = (3, 8, 31.4) rad/s about its centre, so it
tumbles (torque-free, gyroscopic terms at work), 0.1 s. Reference: the FE model of the same
mesh (prm/spinning_bar.prm, 8 Q2, E x 1000 so the bar is nearly rigid, Newmark dt = 5e-4).
Rigid body by BDF (IDA) and by HHT (dt = 2.5e-4): tip displacement histories within 1e-3 of
their motion; BDF kinetic energy constant to 1e-5, centre at rest (1e-6 mm)."""
from _harness import run, prm, check_below, finish

geometry = ['Mesh/Geometry parameters=L=400, a=10, b=20',
            'Initial conditions/Angular velocity=3, 8, 31.41592653589793',
            'Time integration/End time=0.1', 'Output/VTU interval=0']
fe = run(prm('spinning_bar.prm'), 'mb_spin_fe', geometry + ["Body BAR/Young's modulus=7e7"])
for scheme in ['Multibody BDF', 'Multibody HHT']:
    mb = run(prm('spinning_bar.prm'), 'mb_spin_' + scheme.split()[1],
             geometry + ['Analysis=Multibody', 'Time integration/Scheme=' + scheme.split()[1], 'Body BAR/Multibody model=Rigid',
                         'Time integration/Time step size=2.5e-4'])
    for c in ['TIP_ux', 'TIP_uy', 'TIP_uz']:
        d = abs(mb[c] - fe[c]).max() / (fe[c].max() - fe[c].min())
        check_below(f'{scheme}: {c} max |rigid - FE| / FE motion', d, 1e-3)
    check_below(f'{scheme}: centre displacement (mm)', max(abs(mb['CENTER_u' + x]).max() for x in 'xyz'), 1e-6)
    if scheme == 'Multibody BDF':
        ek = mb['E_kin']
        check_below('BDF: kinetic energy (max - min) / mean', (ek.max() - ek.min()) / ek.mean(), 1e-5)
finish()
