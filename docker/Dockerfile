# Container images of the sorter service, one multi-stage Dockerfile with three targets
# (docker/README.md, docs/deploy.md):
#   server   sorterd (+ sorter-worker for local workers, sorterctl)       sorter-server
#   worker   sorter-worker only, for remote workers (--server)             sorter-worker
#   nightly  Debian's Python + the client package, for the nightly sweep   sorter-nightly
# Built from the repository root (the context) with the same bootstrap script as a
# developer machine and CI, so all three use one package list:
#   docker build -f docker/Dockerfile --target server  -t sorter-server:0.1.0 .
#   docker build -f docker/Dockerfile --target worker  -t sorter-worker:0.1.0 .
#   docker build -f docker/Dockerfile --target nightly -t sorter-nightly:0.1.0 .
# The images run as the unprivileged user "sorter" (uid 10001); /data is its volume.

# ---- build: every binary and the Python stubs ------------------------------------------
FROM debian:12 AS build
WORKDIR /src
COPY scripts/bootstrap.sh scripts/bootstrap.sh
RUN bash scripts/bootstrap.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSORTER_BUILD_BENCH=OFF \
 && cmake --build /build --target sorterd sorter-worker sorterctl sorter_python_stubs \
 && strip --strip-debug /build/bin/sorterd /build/bin/sorter-worker /build/bin/sorterctl

# ---- runtime: the shared libraries the binaries link, nothing to build with ------------
FROM debian:12 AS runtime
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libhdf5-103-1 libsqlite3-0 libgomp1 libcpp-httplib0.11 libssl3 ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /data --shell /usr/sbin/nologin sorter \
 && install -d -o sorter -g sorter -m 0750 /data
USER 10001:10001
WORKDIR /data

# ---- worker: leases jobs from a sorterd over gRPC (TLS + worker token) -------------------
FROM runtime AS worker
COPY --from=build /build/bin/sorter-worker /usr/local/bin/
# --server, --tls-ca and the token come from the deployment (compose.yaml, k8s/worker.yaml).
ENTRYPOINT ["sorter-worker"]
CMD ["--server", "sorterd:50051", "--log-format", "json"]

# ---- nightly: the nightly sweep script (clients/python/nightly_sweep.py) ----------------
FROM debian:12 AS nightly
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      python3 python3-grpcio python3-protobuf python3-numpy python3-matplotlib ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /reports --shell /usr/sbin/nologin sorter \
 && install -d -o sorter -g sorter -m 0750 /reports
COPY --from=build /build/python /opt/sorter/python
COPY clients/python /opt/sorter/clients/python
COPY scenarios /opt/sorter/scenarios
ENV PYTHONPATH=/opt/sorter/python:/opt/sorter/clients/python MPLBACKEND=Agg
USER 10001:10001
WORKDIR /reports
# SORTER_SERVER, SORTER_TOKEN and SORTER_TLS_CA come from the deployment.
ENTRYPOINT ["/usr/bin/python3", "/opt/sorter/clients/python/nightly_sweep.py"]
CMD ["--scenario", "/opt/sorter/scenarios/seed_sweep_section6.json", "--reports", "/reports"]

# ---- server (the default target): sorterd with its local workers' binary ---------------
FROM runtime AS server
COPY --from=build /build/bin/sorterd /build/bin/sorter-worker /build/bin/sorterctl /usr/local/bin/
VOLUME /data
# gRPC, HTTP/JSON API and dashboard, metrics (--metrics-port).
EXPOSE 50051 8080 9090
ENTRYPOINT ["sorterd"]
CMD ["--data", "/data", "--host", "0.0.0.0", "--port", "50051", "--http-port", "8080", "--log-format", "json"]
