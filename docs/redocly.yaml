# @redocly/cli's checks of docs/openapi.yaml (tools/lint, test openapi_lint): the
# recommended rules, except a 4XX for every operation: /healthz and /metrics answer GET
# with 200 or 503 only, and inventing an error for them would make the description false.
extends:
  - recommended
rules:
  operation-4xx-response: off
