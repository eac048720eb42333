#!/usr/bin/env bash
# The protos' checks with buf (the version tools/lint/package.json pins, installed by
# scripts/bootstrap.sh): `buf lint` (buf.yaml: STANDARD, with the resource-style RPC names
# excepted) and `buf breaking` against proto/api-baseline.json, the image of the last
# released API. A release refreshes the baseline:
#   tools/lint/node_modules/.bin/buf build -o proto/api-baseline.json   (with source info: breaking needs it)
set -euo pipefail
cd "$(dirname "$0")/.."
BUF=tools/lint/node_modules/.bin/buf
if [ ! -x "$BUF" ]; then
  echo "lint_proto: $BUF is missing; run scripts/bootstrap.sh (it runs npm ci in tools/lint)" >&2
  exit 1
fi
"$BUF" lint
"$BUF" breaking --against proto/api-baseline.json
echo "lint_proto: buf lint and buf breaking (against proto/api-baseline.json) passed"
