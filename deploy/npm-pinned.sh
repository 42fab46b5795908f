# Sourced by the fetch-*.sh scripts: a pinned npm package set, installed once per lockfile.
#
#   npm_pinned_install NAME PACKAGE_DIR DEST
#     exits 0 ("NAME: DEST is current") when DEST's stamp holds the hash of
#     PACKAGE_DIR/package-lock.json; else runs `npm ci` of PACKAGE_DIR's package.json and lockfile
#     in a scratch folder, removed on exit, and sets $work to it (node_modules under it).
#   npm_pinned_done
#     writes DEST's stamp and says so; call it after copying from $work.
npm_pinned_install() {
  npm_pinned_name="$1"
  npm_pinned_dest="$3"
  local lock="$2/package-lock.json"
  npm_pinned_stamp="$npm_pinned_dest/.package-lock.sha256"
  npm_pinned_want="$(sha256sum "$lock" | cut -d' ' -f1)"
  if [[ -f "$npm_pinned_stamp" && "$(cat "$npm_pinned_stamp")" == "$npm_pinned_want" ]]; then
    echo "$npm_pinned_name: $npm_pinned_dest is current"
    exit 0
  fi
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  cp "$2/package.json" "$lock" "$work/"
  npm ci --prefix "$work" --no-audit --no-fund --ignore-scripts --omit=dev >/dev/null
  mkdir -p "$npm_pinned_dest"
}

npm_pinned_done() {
  echo "$npm_pinned_want" > "$npm_pinned_stamp"
  echo "$npm_pinned_name: wrote $npm_pinned_dest"
}
