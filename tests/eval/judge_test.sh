#!/usr/bin/env bash
# ctest EvalJudge (label eval): installs the judge's pinned npm packages (eval/install.sh), then
# runs judge_test.js with the gaia-tool under test.
#   tests/eval/judge_test.sh GAIA_TOOL SCRATCH_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bash "$here/../../eval/install.sh"
exec node "$here/judge_test.js" "$@"
