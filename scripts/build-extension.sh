#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the Blender 4.2+ extension, build/pencilvox-extension.zip:
#   1. the build venv .venvs/build-extension from /usr/bin/python3 with the
#      pinned scripts/build-extension.requirements.txt (kept while it matches);
#   2. the wheel of the native module _pencilvox for CPython 3.11, built from
#      the project's CMake by scikit-build-core (pyproject.toml) in the
#      persistent build/wheel (incremental: Ninja + ccache) -> build/wheel-dist/;
#   3. `auditwheel repair`: every shared library the module needs, except
#      glibc's and the others the manylinux policy allows (docs/EXTENSION.md),
#      copied into the wheel -> build/wheelhouse/ (skipped when the wheel
#      from step 2 is byte-identical to the one last repaired);
#   4. scripts/make_addon_zip.py --extension: addon/pencilvox's files,
#      blender_manifest.toml (addon/blender_manifest.toml.in with the CMake
#      project version) and wheels/<the repaired wheel>.
# scripts/build.sh runs this after the CMake build. Install the zip with
# Edit > Preferences > Get Extensions > Install from Disk.
# PENCILVOX_EXTENSION_ZIP overrides the output; CMAKE_BUILD_PARALLEL_LEVEL
# the build's jobs (default: nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
VENV=.venvs/build-extension
REQ=scripts/build-extension.requirements.txt
WHEEL_BUILD=build/wheel          # pyproject.toml's build-dir
DIST=build/wheel-dist
HOUSE=build/wheelhouse
OUT=${PENCILVOX_EXTENSION_ZIP:-build/pencilvox-extension.zip}
say() { echo "build-extension.sh: $*"; }

# 1. The build venv.
if ! { [ -x "$VENV/bin/python" ] && cmp -s "$REQ" "$VENV/.requirements"; }; then
  say "making $VENV"
  rm -rf "$VENV"
  mkdir -p .venvs
  /usr/bin/python3 -m venv "$VENV"
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-deps -r "$REQ"
  "$VENV/bin/python" -m pip check
  cp "$REQ" "$VENV/.requirements"
fi
# The venv's patchelf first on PATH (auditwheel looks it up there).
export PATH="$PWD/$VENV/bin:$PATH"

# 2. The wheel, for /usr/bin/python3 (the venv's interpreter) = CPython 3.11.
mkdir -p "$DIST" "$HOUSE"
rm -f "$DIST"/*.whl
t=$SECONDS
CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)} \
  nice -n 10 "$VENV/bin/python" -m build --wheel --no-isolation --outdir "$DIST" . \
  > "$DIST/build.log" 2>&1 || { tail -40 "$DIST/build.log" >&2; say "wheel build failed (log: $DIST/build.log)" >&2; exit 1; }
raw=$(ls "$DIST"/*.whl)
say "built $(basename "$raw") in $((SECONDS - t)) s"

# The version: the CMake project's, as CMake read it from project().
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$WHEEL_BUILD/CMakeCache.txt")
[ -n "$version" ] || { say "no CMAKE_PROJECT_VERSION in $WHEEL_BUILD/CMakeCache.txt" >&2; exit 1; }

# 3. Bundle the shared libraries. Skipped when nothing it depends on changed:
# the raw wheel's files, the build venv's pins, and each system library the
# module loads (path, size, mtime: an apt upgrade re-bundles).
sum=$(/usr/bin/python3 - "$raw" "$REQ" <<'PY'
import hashlib, os, subprocess, sys, tempfile, zipfile
wheel, req = sys.argv[1:3]
h = hashlib.sha256(open(req, "rb").read())
with zipfile.ZipFile(wheel) as z, tempfile.TemporaryDirectory() as tmp:
    for info in sorted(z.infolist(), key=lambda i: i.filename):
        data = z.read(info)
        h.update(("%s %s\n" % (info.filename, hashlib.sha256(data).hexdigest())).encode())
        if info.filename.endswith(".so"):
            so = os.path.join(tmp, os.path.basename(info.filename))
            with open(so, "wb") as fh:
                fh.write(data)
            out = subprocess.run(["ldd", so], capture_output=True, text=True).stdout
            for line in sorted(out.splitlines()):
                path = line.split("=>")[-1].split("(")[0].strip()
                st = os.stat(path) if os.path.isabs(path) and os.path.exists(path) else None
                h.update(("%s %s\n" % (path, (st.st_size, st.st_mtime_ns) if st else "")).encode())
print(h.hexdigest())
PY
)
repaired=$(ls "$HOUSE"/*.whl 2>/dev/null || true)
if [ -n "$repaired" ] && [ "$(wc -l <<<"$repaired")" = 1 ] && [ "$(cat "$HOUSE/.source-sha256" 2>/dev/null)" = "$sum" ]; then
  say "$(basename "$repaired") is up to date"
else
  t=$SECONDS
  rm -f "$HOUSE"/*.whl "$HOUSE/.source-sha256"
  nice -n 10 auditwheel repair -w "$HOUSE" "$raw" > "$HOUSE/repair.log" 2>&1 \
    || { tail -20 "$HOUSE/repair.log" >&2; say "auditwheel repair failed (log: $HOUSE/repair.log)" >&2; exit 1; }
  repaired=$(ls "$HOUSE"/*.whl)
  echo "$sum" > "$HOUSE/.source-sha256"
  say "repaired into $(basename "$repaired") in $((SECONDS - t)) s"
fi

# 4. The extension zip.
/usr/bin/python3 scripts/make_addon_zip.py --extension --addon addon/pencilvox \
  --manifest addon/blender_manifest.toml.in --version "$version" --wheel "$repaired" -o "$OUT"
say "$OUT: $(du -m "$OUT" | cut -f1) MiB (the wheel $(du -m "$repaired" | cut -f1) MiB), $((SECONDS - start)) s in all"
