# Everything of the sorter service lives in one namespace (docs/deploy.md).
apiVersion: v1
kind: Namespace
metadata:
  name: sorter
  labels:
    app.kubernetes.io/part-of: sorter
