"""What /proc says of another process: CPU time and peak memory (for the benchmarks' figures)."""
from __future__ import annotations

import os


def cpu_seconds(pid: int) -> float:
    """s of CPU (user + system) the process has used so far."""
    with open(f'/proc/{pid}/stat') as fh:
        fields = fh.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def vm_hwm_kib(pid: int) -> int:
    """KiB, the process's peak resident memory (VmHWM)."""
    with open(f'/proc/{pid}/status') as fh:
        for line in fh:
            if line.startswith('VmHWM:'):
                return int(line.split()[1])
    return 0
