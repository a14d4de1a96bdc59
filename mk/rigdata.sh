#!/bin/sh
# mk/rigdata.sh: the CL-100 stand-in recordings in rigdata/ (`make rigdata`).
#
# For each design and each of its [condition.N], a recording rigdata/<design>-<N>.wav with
# its sidecar, made by `gearrig simulate --rig`: the simulated journal accelerations passed
# through a measurement chain (src/vsensor/vsensor.c, rig_chain; docs/rigdata.md) and
# written as 24-bit PCM at +-50 g. A setup whose sidecar says provenance = measured is a
# real recording a user put there: it is kept, never overwritten.
set -eu
GEARRIG=${GEARRIG:-./gearrig}
out=rigdata
mkdir -p "$out"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearrig-rigdata.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
for config in configs/gmbp.ini configs/osg.ini; do
    "$GEARRIG" simulate "$config" --rig -o "$tmp" >"$tmp/log.txt"
    for ini in "$tmp"/*.ini; do
        name=$(basename "$ini" .ini)
        if [ -f "$out/$name.ini" ] && grep -q '^provenance *= *measured' "$out/$name.ini"; then
            echo "rigdata: $out/$name.ini is a measured recording: kept"
            rm -f "$tmp/$name.ini" "$tmp/$name.wav"
            continue
        fi
        # The sidecar names its gear config relative to itself: rewrite for rigdata/.
        sed "s|^gear = .*|gear = ../$config|" "$ini" >"$out/$name.ini.tmp"
        mv "$tmp/$name.wav" "$out/$name.wav"
        mv "$out/$name.ini.tmp" "$out/$name.ini"
        rm -f "$ini"
        echo "rigdata: $out/$name.wav and $out/$name.ini (synthetic stand-in)"
    done
done
