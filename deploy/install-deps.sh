#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and run.
# Idempotent and non-interactive; used by CI (.ci/run), ./gaia and the Dockerfile.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates openssl
  # core libraries
  libeigen3-dev libabsl-dev libzip-dev zlib1g-dev nlohmann-json3-dev libopenimageio-dev
  # gRPC service (protobuf-compiler-grpc must sit beside libgrpc++-dev for its CMake config)
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler libssl-dev prometheus-cpp-dev
  # tests and benchmarks; python3-skimage ships the public-domain portraits the face tests use
  libgtest-dev libgmock-dev libbenchmark-dev python3-skimage
  # landmark fitting (photo avatars, tracking) and the entropy coder of quantized Gaussian buffers
  libceres-dev libzstd-dev
  # Python side of tests and tools (/usr/bin/python3; torch for the golden references)
  python3 python3-numpy python3-torch python3-grpcio
  # deployment config lint (tests/deploy), a real Prometheus for the scrape test, nginx as the
  # gRPC proxy of the scale-out test
  yamllint prometheus nginx
  # neural generator kernels
  libdnnl-dev
  # web viewer (Boost.Beast HTTP + WebSocket) and its browser test (Debian chromium, Playwright)
  libboost-dev chromium
  # sanitizer and libFuzzer builds (clang's runtimes)
  clang libclang-rt-14-dev
)

SUDO=""
if [[ "$(id -u)" -ne 0 ]]; then SUDO="sudo"; fi

# Node.js and npm (the foreign @grpc/grpc-js client test, Playwright for the viewer test): Debian's
# nodejs and npm unless the machine already carries a Node.js with its npm.
if ! command -v npm >/dev/null 2>&1; then PACKAGES+=(nodejs npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The trained face-api weights (npm, pinned by eval/package-lock.json) at the fixed place that is
# the default of gaia-server's --face-models.
$SUDO bash "$(dirname "$0")/fetch-face-models.sh"

# The viewer page's npm JavaScript (fzstd, pinned by web/modules/package-lock.json) at the fixed
# place that is the default of gaia-server's --web-modules.
$SUDO bash "$(dirname "$0")/fetch-web-modules.sh"
