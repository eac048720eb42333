openapi: 3.1.0
info:
  title: sorter HTTP/JSON API
  version: 0.1.0
  summary: HTTP/JSON access to the optical belt sorter simulation service.
  description: |
    sorterd serves this API with `--http-port` (server/http_api.cc), beside the dashboard.
    Every body is protobuf's JSON mapping of a sorter.v1 message (proto/sorter/v1/) in
    lowerCamelCase with every field printed, the same as `sorterctl --format json` and
    `sorter-sim`. Each route is one SorterService call. Three POSTs create, cancel and retry
    jobs; they need `Content-Type: application/json`, which a page on another origin cannot
    send without the CORS preflight (answered only for `--http-cors-origin`). With `--auth-config` every /api route needs the tenant's bearer token, the
    same as gRPC's `authorization` metadata, and another tenant's job is NOT_FOUND.
    Errors are `{"error": {"code", "status", "message"}}` with the gRPC status name and a
    message that names the field or the cause.
  license:
    name: Proprietary
    identifier: LicenseRef-Proprietary
servers:
  - url: http://127.0.0.1:8080
    description: sorterd --http-port 8080 (the port is the operator's)
security:
  - bearer: []
tags:
  - name: jobs
    description: jobs and their results
  - name: service
    description: the service itself
paths:
  /api/v1/capabilities:
    get:
      tags: [service]
      operationId: getCapabilities
      summary: What this server runs (run kinds, limits, engine version)
      responses:
        "200":
          description: sorter.v1.Capabilities
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "401":
          $ref: "#/components/responses/Error"
  /api/v1/jobs:
    get:
      tags: [jobs]
      operationId: listJobs
      summary: The tenant's jobs, newest first, one page
      parameters:
        - name: page_size
          in: query
          description: rows per page, 1 to 1000 (default 100)
          schema:
            type: integer
            minimum: 1
            maximum: 1000
        - name: page_token
          in: query
          description: the previous page's nextPageToken
          schema:
            type: string
        - name: filter
          in: query
          description: e.g. `state=RUNNING AND kind=sorting`
          schema:
            type: string
        - name: parent
          in: query
          description: a sweep's id, for its points
          schema:
            type: string
      responses:
        "200":
          description: sorter.v1.ListJobsResponse (jobs, nextPageToken)
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
    post:
      tags: [jobs]
      operationId: createJob
      summary: Queue a job (CreateJob), validated and priced as over gRPC
      requestBody:
        required: true
        description: 'sorter.v1.CreateJobRequest, e.g. `{"spec": {"scenario": <a scenarios/*.json file>}}`'
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/ProtoMessage"
      responses:
        "200":
          description: sorter.v1.Job, QUEUED (or the cached or idempotent earlier job)
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "415":
          $ref: "#/components/responses/Error"
        "429":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}:cancel:
    post:
      tags: [jobs]
      operationId: cancelJob
      summary: Cancel a queued or running job (CancelJob); no body
      parameters:
        - $ref: "#/components/parameters/JobId"
      responses:
        "200":
          description: sorter.v1.Job
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
        "415":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}:retry:
    post:
      tags: [jobs]
      operationId: retryJob
      summary: Queue a FAILED or DEAD_LETTER job again (RetryJob); no body
      parameters:
        - $ref: "#/components/parameters/JobId"
      responses:
        "200":
          description: sorter.v1.Job, QUEUED
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
        "415":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}:
    get:
      tags: [jobs]
      operationId: getJob
      summary: One job (state, stage, progress, result file)
      parameters:
        - $ref: "#/components/parameters/JobId"
      responses:
        "200":
          description: sorter.v1.Job
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}/results:
    get:
      tags: [jobs]
      operationId: getResults
      summary: A finished job's result tables
      parameters:
        - $ref: "#/components/parameters/JobId"
      responses:
        "200":
          description: sorter.v1.Results (one result kind; the nozzle log is paged at /activations)
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}/rate_series:
    get:
      tags: [jobs]
      operationId: getRateSeries
      summary: A sorting job's running TNR/TPR estimates
      parameters:
        - $ref: "#/components/parameters/JobId"
      responses:
        "200":
          description: sorter.v1.SortingResult with only rateSeries
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}/sweep_table:
    get:
      tags: [jobs]
      operationId: getSweepTable
      summary: A sweep's table, one row per point
      parameters:
        - $ref: "#/components/parameters/JobId"
      responses:
        "200":
          description: sorter.v1.SweepResult
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}/activations:
    get:
      tags: [jobs]
      operationId: listActivations
      summary: A sorting job's nozzle log, one page
      parameters:
        - $ref: "#/components/parameters/JobId"
        - name: page_size
          in: query
          description: rows per page (default and limit the server's)
          schema:
            type: integer
            minimum: 1
        - name: page_token
          in: query
          schema:
            type: string
        - name: nozzle
          in: query
          description: only this nozzle's commands, 0-based along y
          schema:
            type: integer
            minimum: 0
      responses:
        "200":
          description: sorter.v1.ListActivationsResponse (rows, nextPageToken)
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/ProtoMessage"
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
  /api/v1/jobs/{id}/files/{name}:
    get:
      tags: [jobs]
      operationId: getResultFile
      summary: A finished job's file (HDF5 result, nozzle log, snapshots, XDMF), resumable
      description: |
        The bytes of the job's file `name` (its resultFile, or a companion the job lists).
        ETag is the file's SHA-256 in quotes; `If-None-Match` with it gives 304; a `Range`
        request gives 206 with Content-Range.
      parameters:
        - $ref: "#/components/parameters/JobId"
        - name: name
          in: path
          required: true
          schema:
            type: string
        - name: Range
          in: header
          required: false
          schema:
            type: string
            examples: ["bytes=1024-"]
      responses:
        "200":
          description: the whole file
          headers:
            ETag:
              description: '"<sha256 hex>"'
              schema:
                type: string
          content:
            application/x-hdf5:
              schema:
                type: string
                contentMediaType: application/x-hdf5
            application/xml:
              schema:
                type: string
        "206":
          description: the requested range
          content:
            application/x-hdf5:
              schema:
                type: string
                contentMediaType: application/x-hdf5
        "304":
          description: unchanged (If-None-Match matched the ETag)
        "400":
          $ref: "#/components/responses/Error"
        "401":
          $ref: "#/components/responses/Error"
        "404":
          $ref: "#/components/responses/Error"
  /healthz:
    get:
      tags: [service]
      operationId: health
      summary: The orchestrator's probe (the job store answers)
      security: []
      responses:
        "200":
          description: ok
          content:
            text/plain:
              schema:
                type: string
        "503":
          description: what is wrong
          content:
            text/plain:
              schema:
                type: string
  /metrics:
    get:
      tags: [service]
      operationId: metrics
      summary: Prometheus text exposition (aggregate numbers only, no token)
      security: []
      responses:
        "200":
          description: metrics
          content:
            text/plain:
              schema:
                type: string
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: the tenant's token (--auth-config); not needed on a server without it
  parameters:
    JobId:
      name: id
      in: path
      required: true
      description: the job's id, as CreateJob returned it (without "jobs/")
      schema:
        type: string
  responses:
    Error:
      description: an error with its gRPC status
      content:
        application/json:
          schema:
            $ref: "#/components/schemas/Error"
  schemas:
    ProtoMessage:
      type: object
      description: a sorter.v1 message in protobuf's JSON mapping (proto/sorter/v1/)
      additionalProperties: true
    Error:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, status, message]
          properties:
            code:
              type: integer
              description: the HTTP status
            status:
              type: string
              description: the gRPC status name, e.g. NOT_FOUND
            message:
              type: string
