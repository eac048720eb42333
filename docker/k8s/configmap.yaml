# The tenants and the remote workers' credential (sorterd --auth-config, the JSON of
# sorter.v1.AuthConfig; README "Authentication and tenants"). Only SHA-256 hashes of
# tokens are here (`sorterd --hash-token -` prints one), so this is a ConfigMap, not a
# Secret. The hashes below are those of the placeholder tokens of secret.yaml: replace
# both together (docker/make-dev-secrets.sh writes a matching pair).
apiVersion: v1
kind: ConfigMap
metadata:
  name: sorter-auth
  namespace: sorter
  labels:
    app.kubernetes.io/part-of: sorter
data:
  auth.json: |
    {
      "tenants": [
        {"name": "nightly", "tokenSha256": ["1a285ddbb171494566abe507e3b7523f90e67953f98a095196d346d566945ad3"],
         "quotas": {"maxQueuedJobs": 2000}}
      ],
      "workers": [
        {"name": "remote", "tokenSha256": "cee742354ae3573fa2fe062855772f4c708930e16c968273f054456353f4d5cc"}
      ]
    }
