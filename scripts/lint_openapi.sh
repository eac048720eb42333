#!/usr/bin/env bash
# Lints the HTTP API's OpenAPI description (docs/openapi.yaml) with @redocly/cli, the
# version pinned in tools/lint/package.json, which scripts/bootstrap.sh installs (npm ci).
set -euo pipefail
cd "$(dirname "$0")/.."
REDOCLY=tools/lint/node_modules/.bin/redocly
if [ ! -x "$REDOCLY" ]; then
  echo "lint_openapi: $REDOCLY is missing; run scripts/bootstrap.sh (it runs npm ci in tools/lint)" >&2
  exit 1
fi
"$REDOCLY" lint --config docs/redocly.yaml docs/openapi.yaml 2>&1 | grep -v -e "^ *║" -e "^ *╔" -e "^ *╚"
exit "${PIPESTATUS[0]}"
