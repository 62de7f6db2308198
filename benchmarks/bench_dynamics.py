"""Benchmark: simulation of valve, chamber and cap; hysteresis fits on 100 cycles.

Prints its figures and the ratio against a baseline measured in the same run:

1. ``lssa.dynamics.simulate``, 10 s of simulated time at 1 kHz output, a step and a 5 Hz PWM
   (the paper's actuator, 125 kPa, C = 1.5 dm³/(s·bar), b = 0.3, 1 kg, 0.05 N·s/mm), against the
   same ODE with a hand-fused right-hand side (one function, constants as locals, solve_ivp's
   LSODA with the same tolerances, command breakpoints and stop events). Target: <= 0.5 s wall.
   Both lssa methods: ``"LSODA"`` (solve_ivp's LSODA stepped in lssa's own loop, restarts at every
   contact event, the default) and ``"odeint"`` (the same ODE, restarted only at command
   breakpoints).
2. ``fit_hysteresis`` (Bouc-Wen) on 100 cycles of 200 samples (1 % noise), against the same
   least-squares fit with the model evaluated sample by sample in a Python loop (the
   straightforward implementation). Target: <= 1 s. Also the Prandtl-Ishlinskii and Prony fits.

Run: ``python benchmarks/bench_dynamics.py`` (or ``make bench``).
"""

from __future__ import annotations

import math
import os

# One BLAS thread: on a small shared machine a multi-threaded OpenBLAS QR/SVD of a tall matrix
# runs 10-20 times slower than single-threaded; both sides of each ratio run under this setting.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
from _timing import best_of, finish, target

import lssa
from lssa.dynamics import PWM, Mechanics, Pneumatics, Step, System, Valve, simulate
from lssa.dynamics.hysteresis import bouc_wen, fit_hysteresis
from lssa.dynamics.valve import ANR_DENSITY, ANR_TEMPERATURE, GAS_CONSTANT, _laminar_coefficients


def fused_run(actuator, supply, conductance, b, mass, damping, dead, command, duration, rate=1000.0):
    """The same ODE as lssa's (isothermal, 3/2 valve, stops as critically damped springs), fused."""
    from scipy.integrate import solve_ivp

    g = actuator.geometry
    c3, c2, c1, c0 = actuator.stiffness.coefficients
    s0, ns, S = math.sin(g.fold_angle), g.fold_walls * g.fold_length, g.fold_length
    gap = g.outer_wall_radius - g.inner_wall_radius
    core = math.pi * (g.outer_wall_radius**2 - g.inner_wall_radius**2)
    a1 = math.pi * (g.cap_outer_radius**2 - g.cap_inner_radius**2)
    pa = 0.101325
    ps = supply + pa
    T = ANR_TEMPERATURE
    R = GAS_CONSTANT
    alpha, beta = _laminar_coefficients(b, 0.5, 0.999)
    K = conductance * ANR_DENSITY
    lo, hi = 0.0, g.stroke
    k_stop = 1e3
    c_stop = 2.0 * math.sqrt(k_stop * mass)
    flags = {"lo": False, "hi": False}

    def psi(r):
        if r <= b:
            return 1.0
        if r < 0.999:
            x = (r - b) / (1 - b)
            return math.sqrt(1 - x * x)
        s = 1 - r
        return s * (alpha + beta * s)

    def rhs(t, x, u):
        p, m, y, v = x[0], x[1], x[2], x[3]
        yc = lo if y < lo else hi if y > hi else y
        s = s0 + yc / ns
        c = math.sqrt(1 - s * s)
        vol = dead + ns * s * (core + math.pi * S * c * gap)
        dvdy = core + math.pi * S * gap * (c * c - s * s) / c if c > 1e-9 else -1e6
        area = a1 + 2 * math.pi * S * c * gap
        if u >= 0.5:
            q = K * ps * psi(p / ps) if ps >= p else -K * p * psi(ps / p)
        else:
            q = -K * p * psi(pa / p) if p >= pa else K * pa * psi(p / pa)
        temp = p * vol / (m * R)
        dvol = dvdy * v if yc == y else 0.0
        dp = (R * (T * q if q > 0 else temp * q) - p * dvol) / vol
        f = (p - pa) * area - (((c3 * yc + c2) * yc + c1) * yc + c0) - damping * v
        if y < lo:
            d = lo - y
            f += max(k_stop * d - c_stop * min(d / 0.01, 1.0) * v, 0.0)
        elif y > hi:
            d = y - hi
            f -= max(k_stop * d + c_stop * min(d / 0.01, 1.0) * v, 0.0)
        return [dp, q, v, f / mass]

    from scipy.optimize import brentq

    fk = lambda y: ((c3 * y + c2) * y + c1) * y + c0  # noqa: E731
    y0 = brentq(fk, 0.0, hi) if fk(0.0) < 0 else 0.0  # at rest where FK = 0 (as lssa starts)
    s = s0 + y0 / ns
    vol0 = dead + ns * s * (core + math.pi * S * math.sqrt(1 - s * s) * gap)
    x = np.array([pa, pa * vol0 / (R * T), y0, 0.0])
    flags["lo"] = y0 == 0.0
    grid = np.arange(int(duration * rate) + 1) / rate
    breaks = sorted({0.0, *command.breakpoints(0.0, duration), duration})
    out, k, t = [], 0, 0.0
    for seg_end in breaks[1:]:
        u = command.value(0.5 * (t + seg_end))
        while t < seg_end - 1e-12:

            def ev_lo(tt, xx, _u):
                return xx[2] - lo

            def ev_hi(tt, xx, _u):
                return xx[2] - hi

            ev_lo.terminal, ev_lo.direction = True, (1 if flags["lo"] else -1)
            ev_hi.terminal, ev_hi.direction = True, (-1 if flags["hi"] else 1)
            scale = np.array([1e-3, x[1], 1e-2, 1e-1])
            sol = solve_ivp(
                rhs,
                (t, seg_end),
                x,
                method="LSODA",
                args=(u,),
                events=[ev_lo, ev_hi],
                dense_output=True,
                rtol=1e-5,
                atol=1e-5 * scale,
            )
            j = int(np.searchsorted(grid, sol.t[-1], side="right"))
            if j > k:
                out.append(sol.sol(grid[k:j]))
                k = j
            x = sol.y[:, -1].copy()
            if sol.status == 1:
                hit = 0 if sol.t_events[0].size else 1
                t = float(sol.t_events[hit][0])
                x = sol.y_events[hit][0].copy()
                flags["lo" if hit == 0 else "hi"] = not flags["lo" if hit == 0 else "hi"]
            else:
                t = seg_end
    return grid[:k], np.concatenate(out, axis=1)


def bw_loop(x, k, h, beta, gamma, offset):
    """Bouc-Wen n = 1 sample by sample (exact exponential update within each step)."""
    z = 0.0
    out = np.empty(len(x))
    out[0] = k * x[0] + offset
    lam1, lam2 = beta + gamma, gamma - beta
    for i in range(1, len(x)):
        dx = x[i] - x[i - 1]
        s = 1.0 if dx >= 0 else -1.0
        u = s * z
        xi = abs(dx)
        if u >= 0:
            u = 1 / lam1 + (u - 1 / lam1) * math.exp(-lam1 * xi)
        else:
            xs = -math.log(1 + lam2 * u) / lam2 if abs(lam2) > 1e-12 else -u
            if xi < xs:
                u = u * math.exp(lam2 * xi) + math.expm1(lam2 * xi) / lam2 if abs(lam2) > 1e-12 else u + xi
            else:
                u = -math.expm1(-lam1 * (xi - xs)) / lam1
        z = s * u
        out[i] = k * x[i] + h * z + offset
    return out


def main() -> None:
    print(
        f"(OPENBLAS_NUM_THREADS = {os.environ['OPENBLAS_NUM_THREADS']}; load average "
        f"{' '.join(f'{x:.2f}' for x in os.getloadavg())} over 1, 5, 15 min: timings need a quiet machine)"
    )
    paper = lssa.load_actuator("paper")
    supply, C, b, mass, damping, dead = 0.125, 1.5e7, 0.3, 1e-3, 0.05, 2000.0
    system = System.from_actuator(
        paper, Pneumatics(supply, Valve(C, b), dead_volume=dead), Mechanics(mass, damping)
    )
    simulate(system, Step(0.1), 0.05)  # warm the imports
    print(
        "1. simulation, 10 s simulated at 1 kHz output (paper actuator, 125 kPa, C = 1.5 dm3/(s*bar), b = 0.3, 1 kg)"
    )
    print(
        f"   {'command':<18} {'lssa [s]':>9} {'fused [s]':>10} {'ratio':>6} {'target':>7}  {'steps agree':>11}"
    )
    for name, command, method in (
        ("step", Step(0.1), "LSODA"),
        ("pwm 5 Hz", PWM(5.0, 0.5), "LSODA"),
        ("step", Step(0.1), "odeint"),
        ("pwm 5 Hz", PWM(5.0, 0.5), "odeint"),
    ):
        name = f"{name} ({method})"
        t_ours, run = best_of(lambda: simulate(system, command, 10.0, method=method), repeat=3)
        t_base, (tb, xb) = best_of(
            lambda: fused_run(paper, supply, C, b, mass, damping, dead, command, 10.0), repeat=3
        )
        agree = np.max(np.abs(run.extension - xb[2])) if len(tb) == len(run.time) else math.nan
        print(
            f"   {name:<18} {t_ours:9.3f} {t_base:10.3f} {t_ours / t_base:6.2f} {'<= 0.5 s':>7}  {agree:11.2e} mm  {target(f'simulate, {name}', t_ours, 0.5, ' s')}"
        )

    print("2. hysteresis fit, 100 cycles x 200 samples, 1 % noise")
    t = np.linspace(0, 100, 100 * 200 + 1)
    x = 15 * (1 - np.cos(2 * np.pi * t))
    f = bouc_wen(x, 2.0, 3.0, 0.15, 0.05, 1.0)
    f = f + 0.01 * np.ptp(f) * np.random.default_rng(0).standard_normal(len(f))
    np.testing.assert_allclose(
        bw_loop(x, 2.0, 3.0, 0.15, 0.05, 1.0), bouc_wen(x, 2.0, 3.0, 0.15, 0.05, 1.0), atol=1e-9
    )
    fit_hysteresis(x[:2001], f[:2001])  # warm
    t_ours, fit = best_of(lambda: fit_hysteresis(x, f, model="bouc_wen"), repeat=3)

    def baseline():
        from scipy.optimize import least_squares

        first = 200
        p0 = np.array([2.5, 1.0, 0.2, 0.27, 0.0])
        return least_squares(
            lambda p: bw_loop(x, p[0], p[1], p[2], p[3] - p[2], p[4])[first:] - f[first:],
            p0,
            bounds=([-np.inf, 0, 0, 1e-9, -np.inf], np.inf),
            x_scale="jac",
            method="trf",
        )

    t_base, res = best_of(baseline, repeat=1)
    print(
        f"   bouc_wen   lssa {t_ours:.3f} s, per-sample loop {t_base:.3f} s, ratio {t_ours / t_base:.3f} (target <= 1 s: "
        f"{target('Bouc-Wen fit', t_ours, 1.0, ' s')}); k = {fit.parameters['k']:.4f} ± {fit.standard_errors['k']:.1g} (true 2)"
    )
    t_pi, fpi = best_of(lambda: fit_hysteresis(x, f, model="prandtl_ishlinskii"), repeat=3)
    print(f"   prandtl_ishlinskii  {t_pi:.3f} s, RMS {fpi.rms:.3g} N")
    # Prony on data of its own kind: the same 100 cycles through Fe = 2 y + 0.5 with g = (0.3, 0.2),
    # τ = (0.05, 0.5) s (1 % noise)
    from lssa.dynamics.hysteresis import prony

    fv = prony(t, x, [2.0, 0.5], [0.3, 0.2], [0.05, 0.5])
    fv = fv + 0.01 * np.ptp(fv) * np.random.default_rng(1).standard_normal(len(fv))
    t_pr, fpr = best_of(lambda: fit_hysteresis(x, fv, model="prony", time=t), repeat=1)
    print(
        f"   prony      {t_pr:.3f} s, RMS {fpr.rms:.3g} N, g = {np.round(fpr.parameters['g'], 3).tolist()}, "
        f"tau = {np.round(fpr.parameters['tau'], 3).tolist()} s ({'converged' if fpr.success else 'NOT converged: ' + fpr.message})"
    )


if __name__ == "__main__":
    main()
    finish()
