# Secrets of the service. The values here are PLACEHOLDERS that keep the manifests
# complete for the validator (tests/deploy/validate_manifests.py); replace both Secrets
# before the first start, e.g. with docker/make-dev-secrets.sh, which prints the
# `kubectl create secret ... | kubectl apply -f -` commands (docs/deploy.md). Never commit
# real tokens or keys.
#
# sorter-tokens: bearer tokens in plain text. worker-token is what the workers present
# (SORTER_WORKER_TOKEN); nightly-token is the tenant token of the nightly CronJob
# (SORTER_TOKEN). The ConfigMap sorter-auth holds their SHA-256 hashes, and the validator
# checks that the two agree.
apiVersion: v1
kind: Secret
metadata:
  name: sorter-tokens
  namespace: sorter
  labels:
    app.kubernetes.io/part-of: sorter
type: Opaque
stringData:
  worker-token: "placeholder-worker-token-replace-me"
  nightly-token: "placeholder-nightly-token-replace-me"
---
# sorter-tls: the gRPC port's certificate and key (sorterd --tls-cert/--tls-key), and the
# CA that signed it (the workers' and the CronJob's --tls-ca). The certificate must name
# sorterd.sorter.svc, the address the workers dial.
apiVersion: v1
kind: Secret
metadata:
  name: sorter-tls
  namespace: sorter
  labels:
    app.kubernetes.io/part-of: sorter
type: Opaque
stringData:
  tls.crt: "placeholder: PEM certificate of sorterd.sorter.svc"
  tls.key: "placeholder: PEM private key of tls.crt"
  ca.crt: "placeholder: PEM certificate of the CA that signed tls.crt"
