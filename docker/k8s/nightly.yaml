# The nightly velocity sweep (clients/python/nightly_sweep.py, scripts/nightly_example.sh)
# as a CronJob: at 02:00 (the controller's time zone, usually UTC) it submits the sweep as
# tenant "nightly", waits for it, writes REPORTS/DATE/ (sweep.csv, plots, report.html) to
# its volume and compares with the previous night. Exit status 2 (a rate fell by more than
# the threshold) fails the Job, which is what an alert on kube_job_failed sees.
# The request id "nightly-DATE" makes a retried Job re-attach to that night's sweep.
apiVersion: batch/v1
kind: CronJob
metadata:
  name: nightly-sweep
  namespace: sorter
  labels:
    app.kubernetes.io/name: nightly-sweep
    app.kubernetes.io/part-of: sorter
spec:
  schedule: "0 2 * * *"
  concurrencyPolicy: Forbid
  startingDeadlineSeconds: 3600
  successfulJobsHistoryLimit: 3
  failedJobsHistoryLimit: 5
  jobTemplate:
    spec:
      backoffLimit: 1
      # The script waits up to 6 h for the sweep (--timeout).
      activeDeadlineSeconds: 25200
      template:
        metadata:
          labels:
            app.kubernetes.io/name: nightly-sweep
            app.kubernetes.io/part-of: sorter
        spec:
          restartPolicy: Never
          securityContext:
            runAsNonRoot: true
            runAsUser: 10001
            runAsGroup: 10001
            fsGroup: 10001
          containers:
            - name: nightly
              image: sorter-nightly:0.1.0
              imagePullPolicy: IfNotPresent
              args:
                - --scenario=/opt/sorter/scenarios/seed_sweep_section6.json
                - --reports=/reports
                - --threshold=0.05
              env:
                - name: SORTER_SERVER
                  value: sorterd.sorter.svc:50051
                - name: SORTER_TLS_CA
                  value: /etc/sorter/tls/ca.crt
                - name: SORTER_TOKEN
                  valueFrom:
                    secretKeyRef:
                      name: sorter-tokens
                      key: nightly-token
              resources:
                requests:
                  cpu: 100m
                  memory: 256Mi
                limits:
                  cpu: "1"
                  memory: 1Gi
              securityContext:
                allowPrivilegeEscalation: false
                capabilities:
                  drop: ["ALL"]
              volumeMounts:
                - name: reports
                  mountPath: /reports
                - name: tls
                  mountPath: /etc/sorter/tls
                  readOnly: true
          volumes:
            - name: reports
              persistentVolumeClaim:
                claimName: nightly-reports
            - name: tls
              secret:
                secretName: sorter-tls
                items:
                  - key: ca.crt
                    path: ca.crt
---
# The nightly reports, kept across runs: each night compares with the latest before it.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: nightly-reports
  namespace: sorter
  labels:
    app.kubernetes.io/name: nightly-sweep
    app.kubernetes.io/part-of: sorter
spec:
  accessModes: ["ReadWriteOnce"]
  resources:
    requests:
      storage: 1Gi
