#!/usr/bin/env bash
# Installs the Debian packages the project builds and runs with. Idempotent: packages
# already present are skipped, so a provisioned machine pays only a dpkg query.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto
  libeigen3-dev libsqlite3-dev sqlite3 libhdf5-dev hdf5-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev
  python3 python3-numpy python3-h5py python3-matplotlib
  python3-venv python3-pip python3-setuptools python3-wheel
  python3-nbclient python3-nbformat python3-ipykernel python3-nbconvert
  libcpp-httplib-dev chromium python3-grpcio python3-protobuf
  libssl-dev openssl
  python3-yaml python3-kubernetes docker-compose python3-prometheus-client
  python3-paraview xvfb xauth
  clang-14 libclang-rt-14-dev libomp-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Tools from the npm registry, at the versions each folder's package-lock.json pins, with the
# machine's Node.js and npm: tools/lint's linters (tests openapi_lint, proto_lint) and
# tools/browser's puppeteer-core, which drives Debian's Chromium in the dashboard's browser
# test (it downloads no browser).
npm_tools() {
  local here
  here="$(cd "$(dirname "$0")/.." && pwd)"
  if ! command -v npm >/dev/null; then
    echo "bootstrap: npm is missing: the OpenAPI, proto lint and browser tests will fail" >&2
    return
  fi
  if [ ! -x "$here/tools/lint/node_modules/.bin/redocly" ] || [ ! -x "$here/tools/lint/node_modules/.bin/buf" ]; then
    echo "bootstrap: npm ci in tools/lint"
    (cd "$here/tools/lint" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  fi
  if [ ! -f "$here/tools/browser/node_modules/puppeteer-core/package.json" ]; then
    echo "bootstrap: npm ci in tools/browser"
    (cd "$here/tools/browser" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all ${#packages[@]} packages present"
  npm_tools
  exit 0
fi

echo "bootstrap: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get -o DPkg::Lock::Timeout=300 update -qq
$SUDO apt-get install -y -qq --no-install-recommends -o DPkg::Lock::Timeout=300 "${missing[@]}"
npm_tools
echo "bootstrap: done"
