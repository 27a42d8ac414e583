#!/bin/bash
# How even this machine's two virtual CPUs are, and what running on both at once costs each
# (bench/host-probe.c: core throughput, memory latency, memory bandwidth; each kernel alone on
# CPU 0, alone on CPU 1, then on both). A second thread can pay only where "both/one" stays
# near 1 and the two CPUs agree; on a shared host they often do not (bench/README "Threads").
#
#   bash bench/host.sh [ROUNDS [SECONDS]]     (defaults 5 rounds of 1 s per run; needs cc)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${TMPDIR:-/tmp}/mcdem-host-probe
grep -qw avx2 /proc/cpuinfo && grep -qw fma /proc/cpuinfo ||
    { echo "bench/host.sh: the FMA kernel needs AVX2 and FMA, which this CPU lacks" >&2; exit 1; }
cc -O2 -mavx2 -mfma -pthread -o "$bin" "$here/host-probe.c"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$bin" "${1:-5}" "${2:-1}"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
