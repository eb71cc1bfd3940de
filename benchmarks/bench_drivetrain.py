"""Drivetrain benchmark: seed 002's two-stage gearbox against the lumped pair, same run.

Run ``python -m benchmarks.bench_drivetrain [--quick]``. Prints, as CPU time of this process
(best of the repeats, after a first call that compiles the kernels) and as ratios against the
lumped pair's 1 s, 20 kHz record (``simulate("healthy")``, the baseline timed in the same run):

- the two-stage gearbox's 1 s, 20 kHz record, healthy, linear bearings, reduced (the issue's
  target: at most 10x the lumped pair);
- the same with every element cut in 2 and 4 (``refine``), reduced: how the cost grows with
  the element count;
- the full (unreduced) model on 20 ms at its own rate, scaled to 1 s (the full model steps at
  the rate of its highest mode, 145 kHz, so it is timed short);
- the two-stage gearbox with node 5's nonlinear rolling bearing (``two_stage_bearing_outer``);
- seed 003's locomotive drive (helical, 50 slices: a step split at every slice's switch),
  healthy and with the 50 mm breathing shaft crack (``locomotive_healthy``,
  ``locomotive_shaft_crack_50``);
- the assembly engine against today's linear kernel on the lumped pair's own problem (the
  ``LowRankProblem`` form of the same record), kernel only.
"""

from __future__ import annotations

import sys
import time

import numpy as np


def _best(fun, repeats: int) -> float:
    fun()  # compile / warm caches
    out = []
    for _ in range(repeats):
        t0 = time.process_time()
        fun()
        out.append(time.process_time() - t0)
    return min(out)


def _size(rec) -> tuple[int, float, int]:
    """(DOFs integrated, internal rate [Hz], steps) of a drivetrain record."""
    p = rec.plan.problem
    return p.mass.shape[0], rec.plan.fs_internal, p.t.size


def main(argv: list[str] | None = None) -> int:
    from gearmon.simulator.drivetrain.two_stage import two_stage_gearbox
    from gearmon.simulator.dynamics.newmark import linear, low_rank
    from gearmon.simulator.dynamics.newmark.problem import LowRankProblem
    from gearmon.simulator.scenario import load_scenario
    from gearmon.simulator.simulation import plan_run, simulate
    from gearmon.simulator.simulation.drivetrain import simulate_drivetrain

    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    repeats = 2 if quick else 5
    healthy = load_scenario("healthy")
    base = _best(lambda: simulate(healthy), repeats)
    print(f"lumped pair, 1 s at 20 kHz (simulate('healthy')): {base * 1e3:.0f} ms CPU (baseline)")
    kw = {"speed_rpm": 1500.0, "load_torque_nm": 100.0, "sample_rate_hz": 20e3}
    rows = []
    for refine in (1,) if quick else (1, 2, 4):
        box = two_stage_gearbox(refine=refine)
        rec = simulate_drivetrain(box, duration_s=1.0, **kw)
        cost = _best(lambda b=box: simulate_drivetrain(b, duration_s=1.0, **kw), repeats)
        n_el = 29 * refine
        rows.append((f"two-stage, {n_el} elements, reduced", *_size(rec), cost, 1.0))
    box = two_stage_gearbox()
    full = simulate_drivetrain(box, duration_s=0.02, reduce=False, settling_time_s=0.0, **kw)
    cost = _best(
        lambda: simulate_drivetrain(box, duration_s=0.02, reduce=False, settling_time_s=0.0, **kw),
        1,
    )
    rows.append(("two-stage, 29 elements, full (20 ms, x 50)", *_size(full), cost * 50, 0.02))
    for name in ("two_stage_bearing_outer", "locomotive_healthy", "locomotive_shaft_crack_50"):
        scenario = load_scenario(name)
        meta = simulate(scenario).metadata
        cost = _best(lambda s=scenario: simulate(s), 1 if quick else 2)
        rate = meta["internal_rate_hz"]
        steps = round(rate * (1.0 + meta["settling_time_s"]))  # uniform steps, no switches
        rows.append((name, meta["drivetrain"]["dofs_integrated"], rate, steps, cost, 1.0))
    print(f"{'model':44s} {'DOFs':>5s} {'rate kHz':>9s} {'steps':>9s} {'CPU s/1 s':>10s} "
          f"{'x lumped':>9s}")  # fmt: skip
    for name, dofs, rate, steps, cost, dur in rows:
        print(f"{name:44s} {dofs:5d} {rate / 1e3:9.0f} {round(steps / dur):9d} {cost:10.2f} "
              f"{cost / base:9.1f}")  # fmt: skip

    # the engine on the lumped pair's own problem, kernels only
    p = plan_run(healthy).problem
    lp = LowRankProblem.from_newmark(p)
    h = float(np.median(np.diff(p.t)))
    t_lin = _best(lambda: linear.integrate(p, h_uniform=h), 3 * repeats)
    t_low = _best(lambda: low_rank.integrate(lp, h_uniform=h), 3 * repeats)
    print(f"lumped problem: linear kernel {t_lin * 1e3:.1f} ms, assembly engine "
          f"{t_low * 1e3:.1f} ms, ratio {t_low / t_lin:.2f} (target 1.2)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
