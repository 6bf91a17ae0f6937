#!/usr/bin/env bash
# Regenerates the README's pictures headless, from recordings of the runs:
#   docs/five_obstacles.png  five_obstacles at t = 95 s (the path bends round the obstacles)
#   docs/crossing.png        crossing at t = 41.5 s (the body retreats from the disc)
#
# It installs, where they are missing:
#   - Debian's mesa-vulkan-drivers and libvulkan1 (lavapipe: a software Vulkan
#     the Rerun viewer renders with when there is no GPU), with apt-get;
#   - the Rerun viewer, rerun-sdk==0.36.3 from PyPI, with pip.
# Each picture is a run recorded to target/screenshots/, opened by the viewer
# in headless mode (no window, no notification), and saved by the viewer's
# own screenshot call once the file has loaded; the viewer's top bar is cut
# off (with Pillow, which rerun-sdk installs).
#
# Usage: docs/screenshots.sh [OUT_DIR]   (default: docs)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-docs}"
mkdir -p "$out" target/screenshots

if ! python3 -c "import rerun, sys; sys.exit(rerun.__version__ != '0.36.3')" 2>/dev/null; then
    pip install --quiet rerun-sdk==0.36.3
fi
if ! ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1; then
    apt-get install -y -q mesa-vulkan-drivers libvulkan1
fi
rerun analytics disable >/dev/null 2>&1 || true

# The workbench: GTVP_BIN when given (the tests pass the binary they built;
# a `cargo build` there would rebuild the dependencies for another feature
# set), else the dev build.
gtvp="${GTVP_BIN:-}"
if [ -z "$gtvp" ]; then
    cargo build --quiet
    gtvp=./target/debug/gtvp
fi
shoot() {  # NAME T: run NAME in full, recorded up to T s; the picture at T
    local name="$1" at="$2"
    local rrd="target/screenshots/$name.rrd"
    "$gtvp" scene "$name" --record-until "$at" --quiet --save "$rrd"
    python3 - "$rrd" "$out/$name.png" <<'PY'
import os, subprocess, sys, time
from rerun.experimental import ViewerClient

rrd, png = sys.argv[1], os.path.abspath(sys.argv[2])
port = "9878"
env = dict(os.environ, WGPU_BACKEND="vulkan")
viewer = subprocess.Popen(
    ["rerun", "--headless", "--window-size", "1600x900", "--port", port, rrd],
    env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
)
try:
    # The viewer plays a file in as it reads it; give it time to reach the end.
    time.sleep(float(os.environ.get("LOAD_SECONDS", "25")))
    client = ViewerClient.connect(f"rerun+http://127.0.0.1:{port}/proxy")
    if os.path.exists(png):
        os.remove(png)
    client.save_screenshot(png)
    # The viewer writes the file after the call returns: wait until it is
    # there and has stopped growing.
    size = -1
    for _ in range(200):
        time.sleep(0.1)
        now = os.path.getsize(png) if os.path.exists(png) else -1
        if now > 0 and now == size:
            break
        size = now
finally:
    viewer.terminate()
    viewer.wait()
if not os.path.exists(png):
    sys.exit(f"the viewer saved no screenshot to {png}")
# The viewer's top bar (its menu, and badges such as "Software rasterizer"
# that describe this headless machine, not the run) ends at a one-pixel line
# across the window: the picture starts below it. Pillow comes with rerun-sdk.
from PIL import Image
im = Image.open(png).convert("RGB")
w, h = im.size
row = lambda y: {im.getpixel((x, y)) for x in range(0, w, 25)}
cut = next((y + 1 for y in range(8, 80) if len(row(y)) == 1 and row(y) != row(y - 1)), 0)
im.crop((0, cut, w, h)).save(png)
print(f"wrote {png}")
PY
}
shoot five_obstacles 95
shoot crossing 41.5
