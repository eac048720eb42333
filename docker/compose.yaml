# sorterd with a volume, TLS and tenants, and N remote workers leasing over TLS with a
# worker token (docs/deploy.md). From the repository root:
#   docker/make-dev-secrets.sh                                  # docker/secrets/ (once)
#   docker compose -f docker/compose.yaml up -d --build
#   docker compose -f docker/compose.yaml up -d --scale worker=4  # more workers
#   docker compose -f docker/compose.yaml --profile nightly run --rm nightly
# The dashboard is on http://localhost:8080/ (enter the tenant token in its header), the
# Prometheus text on http://localhost:9090/metrics, gRPC with TLS on localhost:50051:
#   SORTER_TOKEN=$(cat docker/secrets/nightly-token) sorterctl --server localhost:50051 \
#     --tls-ca docker/secrets/ca.crt list
# Checked by tests/deploy (docker-compose config, and the cross-checks of
# validate_manifests.py --compose).

x-build: &build
  context: ..
  dockerfile: docker/Dockerfile

services:
  sorterd:
    build:
      <<: *build
      target: server
    image: sorter-server:0.1.0
    command:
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
      - --auth-config=/run/secrets/auth_config
      - --tls-cert=/run/secrets/server_cert
      - --tls-key=/run/secrets/server_key
      - --log-format=json
    ports:
      - "50051:50051"
      - "8080:8080"
      - "9090:9090"
    volumes:
      - sorter-data:/data
    secrets:
      - auth_config
      - server_cert
      - server_key
    healthcheck:
      # No curl in the image: bash's /dev/tcp asks GET /healthz of the metrics listener.
      test: ["CMD", "bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/9090 && printf 'GET /healthz HTTP/1.0\\r\\n\\r\\n' >&3 && head -n1 <&3 | grep -q ' 200 '"]
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 10s
    stop_grace_period: 30s
    restart: unless-stopped

  worker:
    build:
      <<: *build
      target: worker
    image: sorter-worker:0.1.0
    # The server certificate names "sorterd" (docker/make-dev-secrets.sh).
    command:
      - --server=sorterd:50051
      - --tls-ca=/run/secrets/ca_cert
      - --token-file=/run/secrets/worker_token
      - --threads=2
      - --scratch=/tmp/sorter-worker
      - --log-format=json
    depends_on:
      sorterd:
        condition: service_healthy
    secrets:
      - ca_cert
      - worker_token
    deploy:
      replicas: 2
      resources:
        limits:
          cpus: "2"
          memory: 4G
    # A stopping worker fails its job back to the queue; give it time to say so.
    stop_grace_period: 60s
    restart: unless-stopped

  nightly:
    build:
      <<: *build
      target: nightly
    image: sorter-nightly:0.1.0
    profiles: ["nightly"]
    environment:
      SORTER_SERVER: sorterd:50051
      SORTER_TLS_CA: /run/secrets/ca_cert
    # The tenant token from its secret file (the script reads $SORTER_TOKEN).
    entrypoint: ["bash", "-c", "SORTER_TOKEN=$$(cat /run/secrets/nightly_token) exec /usr/bin/python3 /opt/sorter/clients/python/nightly_sweep.py \"$$@\"", "nightly"]
    command: ["--scenario", "/opt/sorter/scenarios/seed_sweep_section6.json", "--reports", "/reports"]
    volumes:
      - nightly-reports:/reports
    secrets:
      - ca_cert
      - nightly_token
    depends_on:
      sorterd:
        condition: service_healthy

secrets:
  auth_config:
    file: ./secrets/auth.json
  server_cert:
    file: ./secrets/tls.crt
  server_key:
    file: ./secrets/tls.key
  ca_cert:
    file: ./secrets/ca.crt
  worker_token:
    file: ./secrets/worker-token
  nightly_token:
    file: ./secrets/nightly-token

volumes:
  sorter-data: {}
  nightly-reports: {}
