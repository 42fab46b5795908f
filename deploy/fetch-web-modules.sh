#!/usr/bin/env bash
# Fetches the JavaScript the viewer page loads from npm (web/modules/package-lock.json: fzstd, MIT,
# the zstd decoder of its client-side GAUSSIANS_Q rendering) and puts it under DEST (default
# /usr/local/share/gaia/web-modules, gaia-server's --web-modules default), served at /modules/.
# Idempotent: a stamp holding the lockfile's hash skips the download when nothing changed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/deploy/npm-pinned.sh"
npm_pinned_install fetch-web-modules "$root/web/modules" "${1:-/usr/local/share/gaia/web-modules}"
cp "$work/node_modules/fzstd/umd/index.js" "$npm_pinned_dest/fzstd.js"
cp "$work/node_modules/fzstd/LICENSE" "$npm_pinned_dest/fzstd.LICENSE"
npm_pinned_done
