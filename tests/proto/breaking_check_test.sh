#!/usr/bin/env bash
# The proto checks can fail: scripts/lint_proto.sh passes on the tree, and buf breaking
# refuses a copy of proto/ in which a field of Job changed its number, against the same
# baseline. (A check that cannot fail would let a wire-incompatible change land.)
#
#   breaking_check_test.sh SOURCE_DIR
set -euo pipefail
SRC=$(cd "$1" && pwd)
bash "$SRC/scripts/lint_proto.sh"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cp -r "$SRC/proto" "$TMP/proto"
cp "$SRC/buf.yaml" "$TMP/buf.yaml"
# Renumber Job's `label` field: the same name, another tag on the wire.
grep -q '  string label = ' "$TMP/proto/sorter/v1/job.proto"
sed -i 's/^\(  string label = \)\([0-9]*\);/\1990;/' "$TMP/proto/sorter/v1/job.proto"
cd "$TMP"
if "$SRC/tools/lint/node_modules/.bin/buf" breaking --against "$SRC/proto/api-baseline.json" > out.txt 2>&1; then
  echo "buf breaking accepted a renumbered field:"; cat out.txt; exit 1
fi
grep -q -i "label" out.txt || { echo "buf breaking failed without naming the field:"; cat out.txt; exit 1; }
echo "breaking check: refused as it should:"; cat out.txt
