"""The HTTP/JSON API of sorterd (server/http_api.h) and its Prometheus endpoint, with the
standard library only (urllib):

    from sorter_client.http import SorterHttpClient
    api = SorterHttpClient("http://127.0.0.1:8080")      # token: $SORTER_TOKEN
    api.job("j0123...")["state"]                          # "JOB_STATE_SUCCEEDED"
    api.metrics()                                         # the /metrics text

The bearer token goes as "Authorization: Bearer <token>", which the server forwards to the
gRPC handlers as the same metadata SorterClient sends: one tenant, one token, both APIs.
Errors are HttpError with the HTTP status and the gRPC code name of the error body
({"error": {"code", "status", "message"}}): 401 UNAUTHENTICATED without a valid token, 404
NOT_FOUND also for another tenant's job.
"""
import json
import os
import urllib.error
import urllib.parse
import urllib.request

from sorter_client.client import resolve_token


class HttpError(RuntimeError):
    def __init__(self, status, code, message):
        super().__init__(f"HTTP {status} {code}: {message}")
        self.status, self.code, self.message = status, code, message


class SorterHttpClient:
    def __init__(self, base_url=None, token=None, timeout=30.0, ssl_context=None):
        """base_url: "http://host:port" of sorterd --http-port (None: $SORTER_HTTP, else
        http://127.0.0.1:8080); token: a bearer token (None: $SORTER_TOKEN; "": none)."""
        base_url = base_url or os.environ.get("SORTER_HTTP") or "http://127.0.0.1:8080"
        if "://" not in base_url:
            base_url = "http://" + base_url
        self.base_url = base_url.rstrip("/")
        self._token = resolve_token(token)
        self._timeout = timeout
        self._ssl_context = ssl_context

    def _request(self, path, params=None, accept="application/json"):
        url = self.base_url + path
        if params:
            url += "?" + urllib.parse.urlencode({k: v for k, v in params.items() if v not in (None, "")})
        headers = {"Accept": accept}
        if self._token:
            headers["Authorization"] = f"Bearer {self._token}"
        req = urllib.request.Request(url, headers=headers, method="GET")
        try:
            with urllib.request.urlopen(req, timeout=self._timeout, context=self._ssl_context) as res:
                return res.read().decode("utf-8")
        except urllib.error.HTTPError as e:
            body = e.read().decode("utf-8", "replace")
            try:
                err = json.loads(body)["error"]
                raise HttpError(e.code, err.get("status", ""), err.get("message", "")) from None
            except (ValueError, KeyError, TypeError):
                raise HttpError(e.code, "", body.strip() or e.reason) from None

    def get(self, path, **params):
        """GET /api/v1/<path> as parsed JSON."""
        return json.loads(self._request("/api/v1/" + path.lstrip("/"), params))

    def capabilities(self):
        return self.get("capabilities")

    def list_jobs(self, filter="", parent="", page_size=0, page_token=""):
        """One page: {"jobs": [...], "nextPageToken": "..."}."""
        return self.get("jobs", filter=filter, parent=parent, page_size=page_size or None, page_token=page_token)

    def jobs(self, filter="", parent="", page_size=0):
        """Every job matching filter, all pages."""
        token = ""
        while True:
            page = self.list_jobs(filter=filter, parent=parent, page_size=page_size, page_token=token)
            yield from page.get("jobs", [])
            token = page.get("nextPageToken", "")
            if not token:
                return

    def job(self, job_id):
        return self.get("jobs/" + urllib.parse.quote(job_id, safe=""))

    def results(self, job_id):
        return self.get("jobs/" + urllib.parse.quote(job_id, safe="") + "/results")

    def metrics(self):
        """The Prometheus text of GET /metrics (sent without the token: it needs none)."""
        url = self.base_url + "/metrics"
        req = urllib.request.Request(url, headers={"Accept": "text/plain"}, method="GET")
        with urllib.request.urlopen(req, timeout=self._timeout, context=self._ssl_context) as res:
            return res.read().decode("utf-8")
