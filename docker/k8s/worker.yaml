# Remote workers: each pod is one sorter-worker leasing jobs from sorterd over gRPC with
# TLS and the worker token. They keep no state (a job's result is uploaded before it
# counts; a lost worker's lease lapses and the job is retried), so they scale freely:
#   kubectl -n sorter scale deployment/sorter-worker --replicas=8
# or let the HorizontalPodAutoscaler below follow their CPU use.
#
# No liveness or readiness probe: a worker serves no port, and its liveness is the lease
# heartbeat the server already watches (a hung worker's lease expires and its job goes
# back to the queue, sorter_lease_expiries_total). A probe that asked sorterd would
# restart every worker whenever the server is briefly unavailable.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: sorter-worker
  namespace: sorter
  labels:
    app.kubernetes.io/name: sorter-worker
    app.kubernetes.io/part-of: sorter
spec:
  replicas: 2
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 1
      maxSurge: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: sorter-worker
  template:
    metadata:
      labels:
        app.kubernetes.io/name: sorter-worker
        app.kubernetes.io/part-of: sorter
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      # SIGTERM: the worker stops its job and reports it, then exits.
      terminationGracePeriodSeconds: 60
      containers:
        - name: worker
          image: sorter-worker:0.1.0
          imagePullPolicy: IfNotPresent
          # The Service's name in this namespace, as the server certificate names it.
          args:
            - --server=sorterd.sorter.svc:50051
            - --tls-ca=/etc/sorter/tls/ca.crt
            - --threads=2
            - --scratch=/scratch/jobs
            - --log-format=json
          env:
            - name: SORTER_WORKER_TOKEN
              valueFrom:
                secretKeyRef:
                  name: sorter-tokens
                  key: worker-token
            # The pod's name: the worker id in job records and in
            # sorter_worker_sphere_steps_per_second{worker}.
            - name: SORTER_WORKER_ID
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
          # --threads matches the CPU limit: the engine's threads each want a core.
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: scratch
              mountPath: /scratch
            - name: tls
              mountPath: /etc/sorter/tls
              readOnly: true
      volumes:
        # Result files before upload (a long sorting run's HDF5 file is tens of MB).
        - name: scratch
          emptyDir:
            sizeLimit: 10Gi
        - name: tls
          secret:
            secretName: sorter-tls
            items:
              - key: ca.crt
                path: ca.crt
---
# Workers by CPU use: a worker with a job uses its two cores, an idle one almost none.
apiVersion: autoscaling/v1
kind: HorizontalPodAutoscaler
metadata:
  name: sorter-worker
  namespace: sorter
  labels:
    app.kubernetes.io/name: sorter-worker
    app.kubernetes.io/part-of: sorter
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: sorter-worker
  minReplicas: 1
  maxReplicas: 8
  targetCPUUtilizationPercentage: 60
