#!/usr/bin/env bash
# Makes the secrets of a development deployment in docker/secrets/ (ignored by git and by
# the image build): a CA and a server certificate for the gRPC port, a worker token, a
# tenant token for the nightly sweep, and the auth config holding their SHA-256 hashes.
#   docker/make-dev-secrets.sh [OUT_DIR]            (default docker/secrets)
# Then `docker compose -f docker/compose.yaml up`, or for Kubernetes the commands printed
# at the end (docs/deploy.md). Existing files are kept, so re-running changes nothing;
# delete the folder to rotate everything.
#
# The server certificate names every address the workers dial: sorterd (compose), the
# Service sorterd in namespace sorter (Kubernetes), localhost. For production use your
# own CA and keep the key out of any repository.
set -euo pipefail
cd "$(dirname "$0")"
OUT=${1:-secrets}
mkdir -p "$OUT"
chmod 0700 "$OUT"
cd "$OUT"

if [ ! -f ca.key ]; then
  openssl req -x509 -newkey rsa:3072 -sha256 -nodes -days 825 -subj "/CN=sorter dev CA" \
    -keyout ca.key -out ca.crt 2>/dev/null
fi
if [ ! -f tls.crt ]; then
  openssl req -newkey rsa:3072 -sha256 -nodes -subj "/CN=sorterd" -keyout tls.key -out tls.csr 2>/dev/null
  cat > tls.ext <<'EOF'
subjectAltName = DNS:sorterd, DNS:sorterd.sorter, DNS:sorterd.sorter.svc, DNS:sorterd.sorter.svc.cluster.local, DNS:localhost, IP:127.0.0.1
extendedKeyUsage = serverAuth
EOF
  openssl x509 -req -in tls.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 825 -sha256 \
    -extfile tls.ext -out tls.crt 2>/dev/null
  rm -f tls.csr tls.ext
fi
# Tokens without a line feed: Kubernetes puts a secret file's bytes into the environment
# variable as they are.
for name in worker-token nightly-token; do
  [ -f "$name" ] || openssl rand -hex 32 | tr -d '\n' > "$name"
done
hash() { sha256sum < "$1" | cut -d' ' -f1; }
if [ ! -f auth.json ]; then
  cat > auth.json <<EOF
{
  "tenants": [
    {"name": "nightly", "tokenSha256": ["$(hash nightly-token)"]}
  ],
  "workers": [
    {"name": "remote", "tokenSha256": "$(hash worker-token)"}
  ]
}
EOF
fi
# Compose mounts file secrets as they are on the host (no uid/mode options outside a
# swarm), and the containers run as uid 10001: the files must be world-readable. The
# folder itself stays 0700, so other users of this machine still cannot reach them.
chmod 0644 ca.crt tls.crt tls.key worker-token nightly-token auth.json
chmod 0600 ca.key

cat <<EOF
secrets in $(pwd): ca.crt tls.crt tls.key worker-token nightly-token auth.json
Kubernetes (replaces the placeholders of docker/k8s/secret.yaml and configmap.yaml):
  kubectl -n sorter create secret generic sorter-tls --from-file=tls.crt --from-file=tls.key --from-file=ca.crt --dry-run=client -o yaml | kubectl apply -f -
  kubectl -n sorter create secret generic sorter-tokens --from-file=worker-token --from-file=nightly-token --dry-run=client -o yaml | kubectl apply -f -
  kubectl -n sorter create configmap sorter-auth --from-file=auth.json --dry-run=client -o yaml | kubectl apply -f -
EOF
