"""Options of the core beyond the default path:
- Rayleigh damping: the free-vibration cantilever with alpha_R M + beta_R K decays at the
  modal damping ratio zeta = alpha_R/(2 omega) + beta_R omega/2 of its first mode (from the
  logarithmic decrement of the tip's peaks, within 5 %), and E_kin + E_int + E_damp stays at
  the initial energy (Newmark) to 1e-3;
- automatic increments: started with too large an increment and a tight error tolerance, the
  run cuts back (logged), grows again and matches the fixed-increment run;
- CG + AMG gives the same history as the direct solver;
- gravity: a static cantilever under its own weight deflects q L^4 / (8 EI) at the tip."""
import math
import numpy as np
from _harness import run, prm, check_close, check_below, finish

E, rho, a, L = 70000.0, 7.8e-9, 10.0, 400.0
I = a**4 / 12
omega = 2 * math.pi * 30.37  # first mode of this mesh (free_vibration.py)
alpha_R, beta_R = 5.0, 2e-5
zeta = alpha_R / (2 * omega) + beta_R * omega / 2
h = run(prm('cantilever_free_vibration.prm'), 'damped',
        [f'Damping/Mass coefficient={alpha_R}', f'Damping/Stiffness coefficient={beta_R}',
         'Time integration/End time=0.1'])
t, y = h['time'], h['TIP_uy']
peaks = [i for i in range(1, len(y) - 1) if y[i] > y[i - 1] and y[i] >= y[i + 1] and y[i] > 0]
decrement = math.log(y[peaks[0]] / y[peaks[-1]]) / (len(peaks) - 1)
zeta_measured = decrement / math.sqrt(4 * math.pi**2 + decrement**2)
check_close('damping ratio of mode 1 from the logarithmic decrement', zeta_measured, zeta, 0.05)
balance = h['E_kin'] + h['E_int'] + h['E_damp']
check_below('|E_kin + E_int + E_damp - E_0| / E_0', np.abs(balance - balance[0]).max() / balance[0], 1e-3)
check_below('E_total drift / E_0', np.abs(h['E_total'] - h['E_total'][0]).max() / balance[0], 1e-3)

# Automatic increments.
fixed = run(prm('cantilever_dynamic.prm'), 'auto_fixed',
            ['Time integration/End time=0.04', 'Time integration/Time step size=2.5e-4',
             'Output/VTU interval=0'])
auto, screen = run(prm('cantilever_dynamic.prm'), 'auto_auto',
                   ['Time integration/End time=0.04', 'Time integration/Time step size=5e-3',
                    'Time integration/Automatic increments=true',
                    'Time integration/Minimum increment=1e-6', 'Time integration/Maximum increment=5e-3',
                    'Time integration/Displacement error tolerance=1e-4', 'Output/VTU interval=0'],
                   with_output=True)
cutbacks = screen.count('cutback at t =')
print(f'  automatic increments: {cutbacks} cutbacks logged')
check_below('automatic increments: -(cutbacks logged)', -cutbacks, -1)
amp = np.abs(fixed['TIP_uy']).max()
check_below('automatic vs fixed increments: max |TIP_uy difference| / amplitude',
            np.abs(auto['TIP_uy'] - fixed['TIP_uy']).max() / amp, 1e-2)

# CG + AMG against the direct solver.
cg = run(prm('cantilever_dynamic.prm'), 'cg_amg',
         ['Time integration/End time=0.04', 'Time integration/Time step size=2.5e-4',
          'Output/VTU interval=0', 'Linear solver/Type=CG+AMG', 'Linear solver/Relative tolerance=1e-12'])
check_below('CG+AMG vs direct: max |TIP_uy difference| / amplitude',
            np.abs(cg['TIP_uy'] - fixed['TIP_uy']).max() / amp, 1e-6)

# MUMPS (Amesos) and UMFPACK against KLU, the default: the same history to round-off.
for solver in ['MUMPS', 'UMFPACK']:
    other = run(prm('cantilever_dynamic.prm'), solver.lower(),
                ['Time integration/End time=0.04', 'Time integration/Time step size=2.5e-4',
                 'Output/VTU interval=0', f'Linear solver/Type={solver}'])
    check_below(f'{solver} vs KLU: max |TIP_uy difference| / amplitude',
                np.abs(other['TIP_uy'] - fixed['TIP_uy']).max() / amp, 1e-9)

# Gravity, static, small deflection: w_tip = q L^4 / (8 EI), q = rho g a^2.
g = 98100.0  # 10 g in mm/s^2: a tip deflection of about 0.1 mm
st = run(prm('cantilever_dynamic.prm'), 'gravity',
         ['Load TIP/Type=Gravity', 'Load TIP/Body=BAR', f'Load TIP/Vector=0, {-g}, 0',
          'Load TIP/Amplitude=', 'Time integration/Scheme=Static', 'Time integration/End time=1',
          'Time integration/Time step size=1', 'Output/Output interval=0', 'Output/VTU interval=0',
          'Mesh/Elements along=32'])
q = rho * g * a * a
check_close('tip deflection under gravity vs q L^4 / (8 EI) (mm)', -st['TIP_uy'][-1],
            q * L**4 / (8 * E * I), 0.01)
finish()
