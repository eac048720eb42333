# One image for sorterd and sorter-worker (choose with the command). Built from the same
# bootstrap script as a developer machine, so the image and CI use one package list.
#   docker build -f docker/Dockerfile -t sorter .
#   docker run -p 50051:50051 -v sorter-data:/data sorter sorterd --data /data --host 0.0.0.0 --port 50051
#   docker run sorter sorter-worker --server sorterd:50051
FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/bootstrap.sh scripts/bootstrap.sh
RUN bash scripts/bootstrap.sh
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSORTER_BUILD_BENCH=OFF \
 && cmake --build build --target sorterd sorter-worker sorterctl sorter-sim

FROM debian:bookworm
RUN apt-get update && apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libhdf5-103-1 libsqlite3-0 libgomp1 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/bin/ /usr/local/bin/
EXPOSE 50051
CMD ["sorterd", "--data", "/data", "--host", "0.0.0.0", "--port", "50051"]
