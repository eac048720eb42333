# buf's checks of proto/ (scripts/lint_proto.sh, test proto_lint): lint with the STANDARD
# rules, and no breaking change against the last released API (proto/api-baseline.json).
version: v2
modules:
  - path: proto
lint:
  use:
    - STANDARD
  except:
    # Our RPCs follow the resource-oriented design of Google's AIP-131..135: Get, Create,
    # Cancel, Retry return the resource itself (Job, Asset, Results, Capabilities), and a
    # stream of chunks carries the same chunk message both ways; renaming them to
    # <Rpc>Response would break every client for no meaning gained.
    - RPC_REQUEST_STANDARD_NAME
    - RPC_RESPONSE_STANDARD_NAME
    - RPC_REQUEST_RESPONSE_UNIQUE
breaking:
  use:
    - FILE
