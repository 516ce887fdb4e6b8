"""Benchmark of the nonlinear critical speed per sample (cooperrider, Kpx, Kpy, Csy at sigma 5 %,
seed 1, vmin 40, vmax 100 m/s), one core (RAILHOPF_THREADS=1, as in a study's worker): the direct
fold solver (``railhopf.analysis.fold``, method "fold-direct") against the previous fold method
(the continuation of the nominal orbit above the fold down to the sample's first fold, method
"fold"), each through the study's ``sample`` on the same samples in one run: the time of each,
their ratio, the samples' nonlinear critical speeds (the lower of the fold and the Hopf point) and
folds, and their largest differences.

Run: RAILHOPF_THREADS=1 python benchmarks/bench_fold.py [SAMPLES]   (default 10; the nominal branch first)
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from railhopf import Problem
from railhopf.analysis.quantities import SampleStudy, sample, study_settings

VARY = ("Kpx", "Kpy", "Csy")
SIGMA = 0.05
VMIN, VMAX = 40.0, 100.0


def main() -> None:
    samples = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    nominal = Problem.of("cooperrider")
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores, "
          f"RAILHOPF_THREADS={os.environ.get('RAILHOPF_THREADS', '(unset)')}")
    t = time.perf_counter()
    settings = study_settings("nonlinear", nominal, VMIN, VMAX, 2.0, 1e-6)
    start = settings["start"]
    assert start is not None, "the nominal branch has no fold"
    print(f"nominal branch and the fold's Jacobian: {time.perf_counter() - t:.1f} s, lower fold "
          f"{start['fold_m_s']:.6f} m/s")
    previous = {**settings, "start": {k: v for k, v in start.items() if k != "fold"}}
    rng = np.random.default_rng(1)
    rows = np.array([[nominal.values[n] for n in VARY]]) * (
        1 + SIGMA * rng.standard_normal((samples, len(VARY))))
    t_new, t_old, dv, df, methods = [], [], [], [], {}
    for i, row in enumerate(rows):
        t0 = time.perf_counter()
        new = sample(SampleStudy("nonlinear", nominal, VARY, settings), row)
        t1 = time.perf_counter()
        old = sample(SampleStudy("nonlinear", nominal, VARY, previous), row)
        t2 = time.perf_counter()
        t_new.append(t1 - t0)
        t_old.append(t2 - t1)
        m = new.info.get("method")
        methods[m] = methods.get(m, 0) + 1
        dv.append(abs(new.value - old.value))
        fn, fo = new.info.get("fold_m_s", np.nan), old.info.get("fold_m_s", np.nan)
        df.append(abs(fn - fo))
        print(f"  sample {i}: direct {t_new[-1]:5.2f} s ({m}), previous {t_old[-1]:5.2f} s ({old.info.get('method')}), "
              f"value {new.value:.6f} / {old.value:.6f} m/s, fold {fn:.6f} / {fo:.6f} m/s, "
              f"differences {dv[-1]:.1e} / {df[-1]:.1e}", flush=True)
    n = len(rows)
    print(f"{n} samples: direct {sum(t_new):.1f} s ({sum(t_new) / n:.3f} s per sample, largest {max(t_new):.2f} s), "
          f"previous {sum(t_old):.1f} s ({sum(t_old) / n:.3f} s per sample), ratio {sum(t_old) / sum(t_new):.2f}")
    print(f"  methods {methods}; largest difference of the values {np.nanmax(dv):.2e} m/s, of the folds "
          f"{np.nanmax(df):.2e} m/s (folds compared: {int(np.isfinite(df).sum())}); "
          f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
