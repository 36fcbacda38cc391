# SPDX-License-Identifier: GPL-3.0-or-later
"""Launch the first-hour UI test (first_hour_test.py) as an artist meets
Blender: its own startup file (the default Cube, Camera and Light), the
add-on installed from the zip, under xvfb-run.

    /usr/bin/python3 blender_tests/ui/first_hour.py --blender /usr/bin/blender \\
        --zip build/pencilvox-addon.zip --out build/first_hour

Blender runs with a fresh temporary HOME, BLENDER_USER_CONFIG,
BLENDER_USER_SCRIPTS, BLENDER_USER_DATAFILES and TMPDIR, so that nothing of
the machine's own configuration (a user startup.blend, preferences, add-ons)
leaks in, and without --factory-startup, so that it loads the startup file an
artist sees on first start.  Exits with the test's code; 77 (skipped) when
xvfb-run is missing; 1 when Blender does not finish within --timeout.
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blender", default=shutil.which("blender") or "blender")
    ap.add_argument("--zip", required=True, help="the legacy add-on zip (ninja addon_zip)")
    ap.add_argument("--out", required=True, help="screenshots, renders, results.json")
    ap.add_argument("--xvfb-run", default=shutil.which("xvfb-run"))
    ap.add_argument("--timeout", type=float, default=420.0)
    ap.add_argument("--delete-cube", action="store_true", help="passed on to first_hour_test.py")
    ap.add_argument("--keep-home", action="store_true", help="keep the temporary HOME (debugging)")
    a = ap.parse_args()
    if not a.xvfb_run:
        print("xvfb-run is missing (apt-get install xvfb xauth): blender_first_hour skipped")
        return 77
    if not os.path.isfile(a.zip):
        print("first_hour: no add-on zip at %s (build the addon_zip target)" % a.zip)
        return 1
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    root = tempfile.mkdtemp(prefix="pv-first-hour-")
    env = dict(os.environ)
    dirs = {}
    for name in ("home", "config", "scripts", "datafiles", "tmp"):
        dirs[name] = os.path.join(root, name)
        os.makedirs(dirs[name])
    env.update(HOME=dirs["home"], BLENDER_USER_CONFIG=dirs["config"],
               BLENDER_USER_SCRIPTS=dirs["scripts"], BLENDER_USER_DATAFILES=dirs["datafiles"],
               TMPDIR=dirs["tmp"], XDG_CONFIG_HOME=os.path.join(dirs["home"], ".config"))
    for k in ("BLENDER_SYSTEM_SCRIPTS", "PYTHONPATH", "PYTHONHOME"):
        env.pop(k, None)
    cmd = [a.xvfb_run, "-a", "-s", "-screen 0 1600x900x24",
           a.blender, "-noaudio", "--enable-event-simulate",
           "--python", os.path.join(HERE, "first_hour_test.py"), "--",
           "--zip", os.path.abspath(a.zip), "--out", out, "--tmp", dirs["tmp"],
           "--user-scripts", dirs["scripts"], "--timeout", str(a.timeout - 30.0)] + (["--delete-cube"] if a.delete_cube else [])
    print(" ".join(cmd), flush=True)
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, env=env, start_new_session=True)
    try:
        code = proc.wait(timeout=a.timeout)
    except subprocess.TimeoutExpired:
        print("first_hour: Blender did not finish within %.0f s: killed" % a.timeout)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        code = 1
    print("first_hour: exit %d after %.0f s" % (code, time.monotonic() - t0), flush=True)
    if a.keep_home:
        print("first_hour: temporary HOME kept in", root)
    else:
        shutil.rmtree(root, ignore_errors=True)
    return code


if __name__ == "__main__":
    sys.exit(main())
