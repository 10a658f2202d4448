"""The run's infrastructure, no physics: its time budget, its spinner, its parallel map.

* :mod:`~vibcalc.runtime.deadline` — one time budget per run (:class:`~vibcalc.runtime.deadline.Deadline`);
* :mod:`~vibcalc.runtime.cpu_clock` — the CPU clock it is counted on (threads and child processes);
* :mod:`~vibcalc.runtime.forked_step` — a step in a forked child, where no alarm can stop it;
* :mod:`~vibcalc.runtime.progress` — a spinner on stderr for long symbolic work (the shell's, never the core's);
* :mod:`~vibcalc.runtime.parallel` — mapping a pure function over processes or a cluster (``--jobs``, ``--dask``);
* :mod:`~vibcalc.runtime.streams` — the process's standard streams (letting go of stdout).

Errors stay in :mod:`vibcalc.errors`.
"""
