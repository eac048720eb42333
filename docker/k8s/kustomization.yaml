# kubectl apply -k docker/k8s   (after replacing the placeholders of secret.yaml and
# configmap.yaml, docs/deploy.md). Every manifest of this folder is listed; the validator
# (tests/deploy/validate_manifests.py) checks that none is missing.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - namespace.yaml
  - secret.yaml
  - configmap.yaml
  - server.yaml
  - worker.yaml
  - nightly.yaml
