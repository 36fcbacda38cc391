# SPDX-License-Identifier: GPL-3.0-or-later
"""What scripts/bench-table.py and scripts/bench-scaling.py share: run one
benchmark in its own process and report its wall time, its peak RSS
(ru_maxrss from wait4, so every benchmark's peak is its own) and how busy the
machine was meanwhile with other work (from /proc/stat), because figures taken
on a shared machine mean little without it."""
import json
import os
import re
import subprocess
import tempfile
import time

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
CLK_TCK = os.sysconf("SC_CLK_TCK")


def busy_cpu_seconds():
    """CPU seconds the whole machine has spent busy since boot (all cores)."""
    with open("/proc/stat") as f:
        fields = [int(v) for v in f.readline().split()[1:]]
    # user nice system idle iowait irq softirq steal guest guest_nice
    user, nice, system, _idle, _iowait, irq, softirq, steal = fields[:8]
    return (user + nice + system + irq + softirq + steal) / CLK_TCK


def run_measured(argv, env=None, cwd=ROOT):
    """Runs argv to completion. Returns a dict: returncode, output (stdout +
    stderr), wall_s, peak_rss_mib (of the child and the descendants it
    waited for), cpu_s (theirs), others_cores (mean cores other processes
    kept busy during the run)."""
    with tempfile.TemporaryFile() as out:
        busy0, t0 = busy_cpu_seconds(), time.monotonic()
        proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=env, cwd=cwd)
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        wall, busy = time.monotonic() - t0, busy_cpu_seconds() - busy0
        out.seek(0)
        output = out.read().decode(errors="replace")
    cpu = usage.ru_utime + usage.ru_stime
    return {
        "returncode": proc.returncode,
        "output": output,
        "wall_s": wall,
        "peak_rss_mib": usage.ru_maxrss / 1024.0,  # KiB on Linux
        "cpu_s": cpu,
        "others_cores": max(0.0, (busy - cpu) / wall) if wall > 0 else 0.0,
    }


def list_benchmarks(binary):
    out = subprocess.run([binary, "--benchmark_list_tests"], capture_output=True, text=True, check=True)
    return [line.strip() for line in out.stdout.splitlines() if line.strip()]


def find_benchmark(binaries, pattern):
    """(binary, full name) of the first benchmark whose name matches the
    regex `pattern` in any of `binaries`, or (None, None)."""
    for binary in binaries:
        if not os.path.exists(binary):
            continue
        for name in list_benchmarks(binary):
            if re.search(pattern, name):
                return binary, name
    return None, None


def run_benchmark(binary, name, repetitions=1, extra=()):
    """Runs the one benchmark `name` of `binary` in a process of its own.
    Returns run_measured's dict plus `runs`: the Google Benchmark JSON entries
    of its iterations (run_type 'iteration'), `times_s`: their real times in
    seconds, and `cpu_times_s`: their CPU times."""
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as tmp:
        out_path = tmp.name
    try:
        argv = [binary, "--benchmark_filter=^" + re.escape(name) + "$", "--benchmark_out=" + out_path,
                "--benchmark_out_format=json", "--benchmark_repetitions=%d" % repetitions, *extra]
        result = run_measured(argv)
        runs = []
        if result["returncode"] == 0:
            with open(out_path) as f:
                runs = [b for b in json.load(f)["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
    finally:
        os.unlink(out_path)
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    result["runs"] = runs
    result["times_s"] = [b["real_time"] * scale[b.get("time_unit", "ns")] for b in runs]
    # With MeasureProcessCPUTime (native/bench): CPU seconds of all threads
    # per iteration, which other processes' load inflates far less.
    result["cpu_times_s"] = [b["cpu_time"] * scale[b.get("time_unit", "ns")] for b in runs]
    return result


def machine_line():
    """One line on the machine and its load right now."""
    load = os.getloadavg()
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%d CPUs (%s), load average %.2f / %.2f / %.2f (1 / 5 / 15 min)" % (
        os.cpu_count(), model or "unknown", *load)
