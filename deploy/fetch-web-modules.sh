#!/usr/bin/env bash
# Fetches the JavaScript the viewer page loads from npm (web/modules/package-lock.json: fzstd, MIT,
# the zstd decoder of its client-side GAUSSIANS_Q rendering) and puts it under DEST (default
# /usr/local/share/gaia/web-modules, gaia-server's --web-modules default), served at /modules/.
# Idempotent: a stamp holding the lockfile's hash skips the download when nothing changed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="${1:-/usr/local/share/gaia/web-modules}"
lock="$root/web/modules/package-lock.json"
stamp="$dest/.package-lock.sha256"
want="$(sha256sum "$lock" | cut -d' ' -f1)"
if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" ]]; then
  echo "fetch-web-modules: $dest is current"
  exit 0
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$root/web/modules/package.json" "$lock" "$work/"
npm ci --prefix "$work" --no-audit --no-fund --ignore-scripts --omit=dev >/dev/null
mkdir -p "$dest"
cp "$work/node_modules/fzstd/umd/index.js" "$dest/fzstd.js"
cp "$work/node_modules/fzstd/LICENSE" "$dest/fzstd.LICENSE"
echo "$want" > "$stamp"
echo "fetch-web-modules: wrote $dest"
