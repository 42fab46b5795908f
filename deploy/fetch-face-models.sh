#!/usr/bin/env bash
# Fetches the trained face-api nets (npm @vladmandic/face-api, MIT; the version pinned by
# eval/package-lock.json) and puts their tfjs weight files (`*-weights_manifest.json` + `.bin`)
# under DEST (default /usr/local/share/gaia/face-models, gaia-server's --face-models default).
# Idempotent: a stamp holding the lockfile's hash skips the download when nothing changed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/deploy/npm-pinned.sh"
npm_pinned_install fetch-face-models "$root/eval" "${1:-/usr/local/share/gaia/face-models}"
models="$work/node_modules/@vladmandic/face-api/model"
for net in ssd_mobilenetv1_model face_landmark_68_model face_recognition_model face_expression_model \
           tiny_face_detector_model; do
  cp "$models/$net-weights_manifest.json" "$models/$net.bin" "$npm_pinned_dest/"
done
cp "$work/node_modules/@vladmandic/face-api/LICENSE" "$npm_pinned_dest/LICENSE" 2>/dev/null || true
npm_pinned_done
