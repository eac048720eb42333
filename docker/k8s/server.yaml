# sorterd: one replica (the SQLite job store has a single writer, DESIGN.md §2) as a
# StatefulSet, so that its volume (jobs.db and results/) follows it across restarts and
# node moves. gRPC speaks TLS (remote workers, sorterctl); the HTTP/JSON API and the
# dashboard are plain HTTP inside the cluster (put an Ingress with TLS in front to expose
# them); /metrics and /healthz have a port of their own that needs no token.
apiVersion: v1
kind: Service
metadata:
  name: sorterd
  namespace: sorter
  labels:
    app.kubernetes.io/name: sorterd
    app.kubernetes.io/part-of: sorter
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: sorterd
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: grpc
    - name: http
      port: 8080
      targetPort: http
    - name: metrics
      port: 9090
      targetPort: metrics
---
# The StatefulSet's governing Service (stable pod DNS name sorterd-0.sorterd-headless).
apiVersion: v1
kind: Service
metadata:
  name: sorterd-headless
  namespace: sorter
  labels:
    app.kubernetes.io/name: sorterd
    app.kubernetes.io/part-of: sorter
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: sorterd
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: sorterd
  namespace: sorter
  labels:
    app.kubernetes.io/name: sorterd
    app.kubernetes.io/part-of: sorter
spec:
  serviceName: sorterd-headless
  replicas: 1
  podManagementPolicy: OrderedReady
  updateStrategy:
    type: RollingUpdate
  selector:
    matchLabels:
      app.kubernetes.io/name: sorterd
  template:
    metadata:
      labels:
        app.kubernetes.io/name: sorterd
        app.kubernetes.io/part-of: sorter
      annotations:
        # For a Prometheus that discovers pods by annotation (docs/observability.md).
        prometheus.io/scrape: "true"
        prometheus.io/port: "9090"
        prometheus.io/path: /metrics
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      # In-flight calls get 2 s, then the store closes (server/main.cc).
      terminationGracePeriodSeconds: 30
      containers:
        - name: sorterd
          image: sorter-server:0.1.0
          imagePullPolicy: IfNotPresent
          args:
            - --data=/data
            - --host=0.0.0.0
            - --port=50051
            - --http-port=8080
            - --http-host=0.0.0.0
            - --metrics-port=9090
            - --workers=0
            - --lease-seconds=30
            - --result-retention-days=90
            - --checkpoint-retention-hours=72
            - --auth-config=/etc/sorter/auth/auth.json
            - --tls-cert=/etc/sorter/tls/tls.crt
            - --tls-key=/etc/sorter/tls/tls.key
            - --log-format=json
          ports:
            - name: grpc
              containerPort: 50051
            - name: http
              containerPort: 8080
            - name: metrics
              containerPort: 9090
          # /healthz answers 200 once the listeners are up and the job store answers.
          startupProbe:
            httpGet:
              path: /healthz
              port: metrics
            periodSeconds: 2
            failureThreshold: 60
          readinessProbe:
            httpGet:
              path: /healthz
              port: metrics
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          livenessProbe:
            httpGet:
              path: /healthz
              port: metrics
            periodSeconds: 20
            timeoutSeconds: 5
            failureThreshold: 6
          resources:
            requests:
              cpu: 500m
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /data
            - name: auth
              mountPath: /etc/sorter/auth
              readOnly: true
            - name: tls
              mountPath: /etc/sorter/tls
              readOnly: true
            # SQLite's temporary files (the root file system is read-only).
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir: {}
        - name: auth
          configMap:
            name: sorter-auth
        - name: tls
          secret:
            secretName: sorter-tls
            items:
              - key: tls.crt
                path: tls.crt
              - key: tls.key
                path: tls.key
  volumeClaimTemplates:
    - metadata:
        name: data
        labels:
          app.kubernetes.io/name: sorterd
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 20Gi
