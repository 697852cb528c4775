"""awdcli: declarative study runner for all-wheel-drive off-road vehicles on deformable soil."""

import os as _os

__version__ = "0.1.0"

#: LLVM optimisation level of the compiled kernels unless ``NUMBA_OPT`` says otherwise. Level 1
#: compiles the simulator's kernels in about 70 % of the time of numba's default level 3 and
#: runs them as fast (``benchmarks/bench_sim.py``: real-time factors within 5 % either way;
#: ``benchmarks/bench_first_run.py`` for the compile). Set before numba is first imported, so it
#: holds for every kernel of the process; a process that imported numba before awdcli keeps its
#: own level.
NUMBA_OPT_DEFAULT = "1"
_os.environ.setdefault("NUMBA_OPT", NUMBA_OPT_DEFAULT)
