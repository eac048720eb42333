#!/usr/bin/python3
"""Validates the deployment files of docker/ without a cluster or a network:

    validate_manifests.py [--compose docker/compose.yaml] [--require-compose-cli] docker/k8s [FILE.yaml ...]

Kubernetes manifests (every *.yaml of a folder, or the files given; multi-document):
  1. Schema: each object is deserialized into the typed models of Debian's
     python3-kubernetes (kubernetes.client.V1StatefulSet, ...), field by field: a field the
     model does not have is an error (with the closest name), so is a value of the wrong
     type (replicas: "2") or a missing required field (a container without a name, a
     Deployment without a selector). The models are those of Kubernetes 1.22, so a field
     newer than that is refused too: the manifests stay valid on every release since.
  2. Cross-checks the API server would not make, or makes only at run time:
     names and labels are well formed; every namespaced object names the Namespace of
     the set; selectors match their pod template's labels; a Service selects some pod and
     its target ports are container ports of those pods; a StatefulSet's serviceName is a
     headless Service; every Secret, ConfigMap, key, volume and PersistentVolumeClaim that
     is referenced exists; probes use ports of their container; every container has CPU
     and memory requests and limits (requests <= limits); files named by flags
     (--auth-config, --tls-*, --token-file, SORTER_TLS_CA) lie in a mounted volume that
     holds that key; --server / SORTER_SERVER names a Service and one of its ports; a
     TLS server's clients use TLS and an auth server's clients send a token; the tokens
     of the Secrets hash to the hashes of the auth config; sorterd runs as exactly one
     replica (one writer of the job store); an HPA targets an existing workload with CPU
     requests; a CronJob's schedule is a valid five-field cron expression; a
     kustomization.yaml lists every manifest of its folder.
Compose (--compose): `docker-compose config -q` (Debian's docker-compose) when installed
(required with --require-compose-cli), and the same kind of cross-checks: secrets,
volumes, depends_on, the workers' --server, TLS and token.

Exit status 0 when everything passes, 1 when a problem was found (each printed), 2 on a
usage error. tests/deploy/validate_manifests_test.py checks that each rule fires.
"""
import argparse
import datetime
import difflib
import hashlib
import json
import os
import posixpath
import re
import shutil
import subprocess
import sys

import yaml

try:
    import kubernetes.client as k8s
except ImportError:  # pragma: no cover - reported by main()
    k8s = None

# (apiVersion, kind) -> model class name of kubernetes.client.
KINDS = {
    ("v1", "Namespace"): "V1Namespace",
    ("v1", "Secret"): "V1Secret",
    ("v1", "ConfigMap"): "V1ConfigMap",
    ("v1", "Service"): "V1Service",
    ("v1", "ServiceAccount"): "V1ServiceAccount",
    ("v1", "PersistentVolumeClaim"): "V1PersistentVolumeClaim",
    ("apps/v1", "Deployment"): "V1Deployment",
    ("apps/v1", "StatefulSet"): "V1StatefulSet",
    ("apps/v1", "DaemonSet"): "V1DaemonSet",
    ("batch/v1", "Job"): "V1Job",
    ("batch/v1", "CronJob"): "V1CronJob",
    ("autoscaling/v1", "HorizontalPodAutoscaler"): "V1HorizontalPodAutoscaler",
    ("policy/v1", "PodDisruptionBudget"): "V1PodDisruptionBudget",
    ("networking.k8s.io/v1", "NetworkPolicy"): "V1NetworkPolicy",
    ("networking.k8s.io/v1", "Ingress"): "V1Ingress",
}
CLUSTER_SCOPED = {"Namespace"}
WORKLOADS = {"Deployment", "StatefulSet", "DaemonSet", "Job", "CronJob"}

DNS_LABEL = re.compile(r"^[a-z0-9]([-a-z0-9]{0,61}[a-z0-9])?$")
DNS_SUBDOMAIN = re.compile(r"^[a-z0-9]([-a-z0-9.]{0,251}[a-z0-9])?$")
PORT_NAME = re.compile(r"^(?=.*[a-z])[a-z0-9]([-a-z0-9]{0,13}[a-z0-9])?$")
LABEL_VALUE = re.compile(r"^([A-Za-z0-9]([-_.A-Za-z0-9]{0,61}[A-Za-z0-9])?)?$")
LABEL_NAME = re.compile(r"^[A-Za-z0-9]([-_.A-Za-z0-9]{0,61}[A-Za-z0-9])?$")
ENV_NAME = re.compile(r"^[-._a-zA-Z][-._a-zA-Z0-9]*$")

# Flags whose value is a file the container reads, and the environment variables that are.
FILE_FLAGS = ("--auth-config", "--tls-cert", "--tls-key", "--tls-ca", "--tls-client-ca", "--token-file")
FILE_ENV = ("SORTER_TLS_CA",)
# Flags whose value is a folder the container writes.
DATA_FLAGS = ("--data", "--reports", "--scratch")

ENUMS = {
    "imagePullPolicy": {"Always", "IfNotPresent", "Never"},
    "protocol": {"TCP", "UDP", "SCTP"},
    "restartPolicy": {"Always", "OnFailure", "Never"},
    "concurrencyPolicy": {"Allow", "Forbid", "Replace"},
    "podManagementPolicy": {"OrderedReady", "Parallel"},
}
SERVICE_TYPES = {"ClusterIP", "NodePort", "LoadBalancer", "ExternalName"}
ACCESS_MODES = {"ReadWriteOnce", "ReadOnlyMany", "ReadWriteMany", "ReadWriteOncePod"}


class Doc:
    """One YAML document: its file, its index in the file, the parsed data."""

    def __init__(self, path, index, data):
        self.path, self.index, self.data = path, index, data

    @property
    def kind(self):
        return self.data.get("kind", "?") if isinstance(self.data, dict) else "?"

    @property
    def name(self):
        meta = self.data.get("metadata") if isinstance(self.data, dict) else None
        return (meta or {}).get("name", "?") if isinstance(meta, dict) else "?"

    @property
    def namespace(self):
        meta = self.data.get("metadata") or {}
        return meta.get("namespace") if isinstance(meta, dict) else None

    def where(self):
        return f"{self.path}[{self.index}] {self.kind}/{self.name}"


class Problems:
    def __init__(self):
        self.items = []

    def add(self, where, message):
        self.items.append(f"{where}: {message}")

    def __bool__(self):
        return bool(self.items)


# ---- schema: the typed models ---------------------------------------------------------------

def _is_int(v):
    return isinstance(v, int) and not isinstance(v, bool)


class _Failed(Exception):
    pass


def convert(value, type_name, path, problems, where):
    """value (parsed YAML) as an instance of type_name (a model name or 'str', 'int',
    'list[...]', 'dict(str, ...)', ...). Adds a problem and raises _Failed on a mismatch."""
    def fail(message):
        problems.add(where, f"{path}: {message}")
        raise _Failed()

    if value is None:
        return None
    if type_name.startswith("list[") and type_name.endswith("]"):
        if not isinstance(value, list):
            fail(f"must be a list, got {type(value).__name__}")
        inner, out, failed = type_name[5:-1], [], False
        for i, item in enumerate(value):
            try:
                out.append(convert(item, inner, f"{path}[{i}]", problems, where))
            except _Failed:
                failed = True
        if failed:
            raise _Failed()
        return out
    if type_name.startswith("dict(") and type_name.endswith(")"):
        if not isinstance(value, dict):
            fail(f"must be a map, got {type(value).__name__}")
        inner, out, failed = type_name[5:-1].split(",", 1)[1].strip(), {}, False
        for k, v in value.items():
            if not isinstance(k, str):
                problems.add(where, f"{path}: key {k!r} must be a string")
                failed = True
                continue
            try:
                out[k] = convert(v, inner, f"{path}.{k}", problems, where)
            except _Failed:
                failed = True
        if failed:
            raise _Failed()
        return out
    if type_name == "str":
        if not isinstance(value, str):
            fail(f"must be a string, got {type(value).__name__} {value!r} (quote it)")
        return value
    if type_name == "int":
        if not _is_int(value):
            fail(f"must be an integer, got {type(value).__name__} {value!r}")
        return value
    if type_name == "float":
        if not (isinstance(value, (int, float)) and not isinstance(value, bool)):
            fail(f"must be a number, got {value!r}")
        return value
    if type_name == "bool":
        if not isinstance(value, bool):
            fail(f"must be true or false, got {value!r}")
        return value
    if type_name in ("datetime", "date"):
        if not isinstance(value, (str, datetime.date)):
            fail(f"must be a time, got {value!r}")
        return value
    if type_name == "object":
        return value  # IntOrString, Quantity, RawExtension: checked by the cross-checks
    cls = getattr(k8s, type_name, None)
    if cls is None:
        fail(f"no model {type_name} in python3-kubernetes")
    if not isinstance(value, dict):
        fail(f"must be a map ({type_name}), got {type(value).__name__} {value!r}")
    by_json = {json_name: attr for attr, json_name in cls.attribute_map.items()}
    kwargs, failed = {}, False
    for key, item in value.items():
        attr = by_json.get(key)
        if attr is None:
            close = difflib.get_close_matches(str(key), list(by_json), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            problems.add(where, f"{path}: unknown field '{key}' in {type_name}{hint}")
            failed = True
            continue
        try:
            kwargs[attr] = convert(item, cls.openapi_types[attr], f"{path}.{key}", problems, where)
        except _Failed:
            failed = True
    if failed:
        raise _Failed()
    try:
        return cls(**kwargs)
    except (ValueError, TypeError) as e:
        message = str(e)
        m = re.match(r"Invalid value for `(\w+)`, must not be `None`", message)
        if m:
            fail(f"missing required field '{cls.attribute_map.get(m.group(1), m.group(1))}' of {type_name}")
        fail(message)


def check_schema(doc, problems):
    data = doc.data
    if not isinstance(data, dict):
        problems.add(doc.where(), "a manifest must be a map")
        return False
    key = (data.get("apiVersion"), data.get("kind"))
    model = KINDS.get(key)
    if model is None:
        known = ", ".join(f"{a} {k}" for a, k in sorted(KINDS))
        problems.add(doc.where(), f"unknown apiVersion/kind {key[0]} {key[1]} (known: {known})")
        return False
    try:
        convert(data, model, "", problems, doc.where())
    except _Failed:
        return False
    return True


# ---- helpers for the cross-checks -------------------------------------------------------------

def pod_template(doc):
    """The pod template (a dict with metadata and spec) of a workload, else None."""
    spec = doc.data.get("spec") or {}
    if doc.kind == "CronJob":
        spec = ((spec.get("jobTemplate") or {}).get("spec")) or {}
    if doc.kind in WORKLOADS:
        return spec.get("template")
    return None


def containers(pod_spec):
    return list(pod_spec.get("containers") or []) + list(pod_spec.get("initContainers") or [])


def quantity(text):
    """A Kubernetes quantity as a float (cores, bytes); None when it does not parse."""
    if _is_int(text) or isinstance(text, float):
        return float(text)
    m = re.fullmatch(r"([0-9]+(?:\.[0-9]+)?)([a-zA-Z]*)", str(text))
    if not m:
        return None
    number, suffix = float(m.group(1)), m.group(2)
    factors = {"": 1, "m": 1e-3, "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12, "P": 1e15, "E": 1e18,
               "Ki": 2 ** 10, "Mi": 2 ** 20, "Gi": 2 ** 30, "Ti": 2 ** 40, "Pi": 2 ** 50, "Ei": 2 ** 60}
    return number * factors[suffix] if suffix in factors else None


def flag_values(args, flag):
    """Values of `flag` in an argument list (--flag=value or --flag value)."""
    out = []
    for i, a in enumerate(args):
        if not isinstance(a, str):
            continue
        if a == flag and i + 1 < len(args):
            out.append(str(args[i + 1]))
        elif a.startswith(flag + "="):
            out.append(a[len(flag) + 1:])
    return out


def command_line(container):
    return [str(a) for a in (container.get("command") or []) + (container.get("args") or [])]


def is_sorterd(container):
    line = command_line(container)
    image = str(container.get("image", ""))
    return (line[:1] == ["sorterd"] or "sorter-server" in image) and "sorter-worker" not in line[:1]


def env_value(container, name):
    """(value, valueFrom) of an environment variable of the container, or (None, None)."""
    for e in container.get("env") or []:
        if isinstance(e, dict) and e.get("name") == name:
            return e.get("value"), e.get("valueFrom")
    return None, None


def cron_field_ok(field, lo, hi, names=()):
    for part in field.split(","):
        step = None
        if "/" in part:
            part, step = part.split("/", 1)
            if not step.isdigit() or int(step) == 0:
                return False
        if part == "*":
            continue
        bounds = part.split("-", 1)
        values = []
        for b in bounds:
            if b.isdigit():
                values.append(int(b))
            elif b.lower() in names:
                values.append(names.index(b.lower()) + lo)
            else:
                return False
        if any(v < lo or v > hi for v in values) or (len(values) == 2 and values[0] > values[1]):
            return False
    return True


def cron_ok(schedule):
    if schedule.strip() in ("@yearly", "@annually", "@monthly", "@weekly", "@daily", "@midnight", "@hourly"):
        return True
    fields = schedule.split()
    if len(fields) != 5:
        return False
    months = ("jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec")
    days = ("sun", "mon", "tue", "wed", "thu", "fri", "sat")
    return (cron_field_ok(fields[0], 0, 59) and cron_field_ok(fields[1], 0, 23) and cron_field_ok(fields[2], 1, 31)
            and cron_field_ok(fields[3], 1, 12, months) and cron_field_ok(fields[4], 0, 7, days))


class Index:
    """The objects of the set by kind and (namespace, name)."""

    def __init__(self, docs):
        self.by_kind = {}
        for d in docs:
            self.by_kind.setdefault(d.kind, {})[(d.namespace, d.name)] = d

    def get(self, kind, namespace, name):
        return self.by_kind.get(kind, {}).get((namespace, name))

    def all(self, kind):
        return list(self.by_kind.get(kind, {}).values())


def object_keys(obj):
    """The keys of a Secret or ConfigMap (data, stringData, binaryData)."""
    keys = set()
    for field in ("data", "stringData", "binaryData"):
        keys |= set((obj.data.get(field) or {}).keys())
    return keys


def object_value(obj, key):
    """A Secret's or ConfigMap's value for key as text (base64 data decoded), or None."""
    import base64
    if key in (obj.data.get("stringData") or {}):
        return obj.data["stringData"][key]
    if key in (obj.data.get("data") or {}):
        value = obj.data["data"][key]
        if obj.kind == "Secret":
            try:
                return base64.b64decode(value).decode("utf-8")
            except (ValueError, UnicodeDecodeError):
                return None
        return value
    return None


def check_labels(where, labels, what, problems):
    for k, v in (labels or {}).items():
        name = k.split("/", 1)[-1]
        prefix = k.split("/", 1)[0] if "/" in k else ""
        if not LABEL_NAME.match(name) or (prefix and not DNS_SUBDOMAIN.match(prefix)):
            problems.add(where, f"{what}: label key '{k}' is not a valid label name")
        if not isinstance(v, str) or not LABEL_VALUE.match(v):
            problems.add(where, f"{what}: label value {v!r} of '{k}' is not a valid label value")


# ---- the cross-checks -----------------------------------------------------------------------

class PodContext:
    """A pod template in its workload, with the mounted volumes resolved."""

    def __init__(self, doc, template):
        self.doc, self.template = doc, template
        self.spec = template.get("spec") or {}
        self.labels = (template.get("metadata") or {}).get("labels") or {}
        self.volumes = {v.get("name"): v for v in self.spec.get("volumes") or [] if isinstance(v, dict)}
        self.claim_templates = set()
        if doc.kind == "StatefulSet":
            for t in (doc.data.get("spec") or {}).get("volumeClaimTemplates") or []:
                self.claim_templates.add(((t or {}).get("metadata") or {}).get("name"))

    def mount_for(self, container, path):
        """(volumeMount, volume or None for a claim template, relative path) holding path."""
        best = None
        for m in container.get("volumeMounts") or []:
            mp = str(m.get("mountPath", "")).rstrip("/") or "/"
            if path == mp or path.startswith(mp + "/") or mp == "/":
                if best is None or len(mp) > len(best[0]):
                    best = (mp, m)
        if best is None:
            return None
        mp, m = best
        rel = posixpath.relpath(path, mp) if path != mp else ""
        if m.get("subPath"):
            rel = posixpath.join(m["subPath"], rel) if rel else m["subPath"]
        return m, self.volumes.get(m.get("name")), rel


def check_pod(pod, index, problems, namespace):
    doc, where = pod.doc, pod.doc.where()
    spec = pod.spec
    check_labels(where, pod.labels, "pod template", problems)
    if doc.kind in ("Job", "CronJob") and spec.get("restartPolicy") not in ("Never", "OnFailure"):
        problems.add(where, "a Job's pods need restartPolicy Never or OnFailure")
    for name in (s.get("name") for s in spec.get("imagePullSecrets") or []):
        if index.get("Secret", namespace, name) is None:
            problems.add(where, f"imagePullSecrets: no Secret '{name}' in namespace {namespace}")
    seen_volumes = set()
    for v in spec.get("volumes") or []:
        name = v.get("name")
        if name in seen_volumes:
            problems.add(where, f"volume '{name}' is defined twice")
        seen_volumes.add(name)
        if not DNS_LABEL.match(str(name)):
            problems.add(where, f"volume name '{name}' is not a DNS label")
        check_volume_refs(where, v, index, namespace, problems)
    used = set()
    ports_seen = {}
    for c in containers(spec):
        cname = c.get("name")
        cw = f"{where} container {cname}"
        if not DNS_LABEL.match(str(cname)):
            problems.add(cw, "container name is not a DNS label")
        image = str(c.get("image") or "")
        if not image:
            problems.add(cw, "no image")
        elif image.endswith(":latest") or ":" not in image.rsplit("/", 1)[-1]:
            problems.add(cw, f"image '{image}' has no fixed tag (':latest' or none)")
        for field in ("imagePullPolicy",):
            if field in c and c[field] not in ENUMS[field]:
                problems.add(cw, f"{field} '{c[field]}' is not one of {sorted(ENUMS[field])}")
        # Ports.
        names = {}
        for p in c.get("ports") or []:
            number, pname = p.get("containerPort"), p.get("name")
            if not _is_int(number) or not 1 <= number <= 65535:
                problems.add(cw, f"containerPort {number!r} is not in 1..65535")
            if pname is not None:
                if not PORT_NAME.match(str(pname)):
                    problems.add(cw, f"port name '{pname}' is not a valid port name (<= 15 of a-z0-9-)")
                if pname in names.values():
                    problems.add(cw, f"port name '{pname}' is used twice")
                names[number] = pname
            if p.get("protocol", "TCP") not in ENUMS["protocol"]:
                problems.add(cw, f"protocol '{p.get('protocol')}' is not one of {sorted(ENUMS['protocol'])}")
            if number in ports_seen:
                problems.add(cw, f"containerPort {number} is also a port of container {ports_seen[number]}")
            ports_seen[number] = cname
        # Probes use this container's ports.
        for probe_name in ("livenessProbe", "readinessProbe", "startupProbe"):
            probe = c.get(probe_name)
            if not probe:
                continue
            handlers = [h for h in ("httpGet", "tcpSocket", "exec", "grpc") if h in probe]
            if len(handlers) != 1:
                problems.add(cw, f"{probe_name}: needs exactly one of httpGet, tcpSocket, exec, got {handlers}")
            for h in ("httpGet", "tcpSocket"):
                if h not in probe:
                    continue
                port = probe[h].get("port")
                if isinstance(port, str) and port not in names.values():
                    problems.add(cw, f"{probe_name}.{h}.port '{port}' is not a port name of the container "
                                     f"(names: {sorted(names.values())})")
                elif _is_int(port) and port not in names:
                    problems.add(cw, f"{probe_name}.{h}.port {port} is not a containerPort of the container")
                if h == "httpGet" and not str(probe[h].get("path", "/")).startswith("/"):
                    problems.add(cw, f"{probe_name}.httpGet.path must start with '/'")
        # Resources: requests and limits of cpu and memory, requests <= limits.
        res = c.get("resources") or {}
        for section in ("requests", "limits"):
            for r in ("cpu", "memory"):
                value = (res.get(section) or {}).get(r)
                if value is None:
                    problems.add(cw, f"resources.{section}.{r} is missing")
                elif quantity(value) is None:
                    problems.add(cw, f"resources.{section}.{r} '{value}' is not a quantity")
        for r in ("cpu", "memory"):
            lo, hi = (res.get("requests") or {}).get(r), (res.get("limits") or {}).get(r)
            if lo is not None and hi is not None and None not in (quantity(lo), quantity(hi)) \
                    and quantity(lo) > quantity(hi):
                problems.add(cw, f"resources.requests.{r} {lo} exceeds the limit {hi}")
        # Environment: names, references.
        for e in c.get("env") or []:
            if not ENV_NAME.match(str(e.get("name", ""))):
                problems.add(cw, f"env name '{e.get('name')}' is not valid")
            if "value" in e and "valueFrom" in e:
                problems.add(cw, f"env {e.get('name')}: value and valueFrom both given")
            src = e.get("valueFrom") or {}
            for ref_field, kind in (("secretKeyRef", "Secret"), ("configMapKeyRef", "ConfigMap")):
                ref = src.get(ref_field)
                if ref:
                    check_key_ref(cw, f"env {e.get('name')}", kind, ref.get("name"), ref.get("key"),
                                  ref.get("optional", False), index, namespace, problems)
        for ef in c.get("envFrom") or []:
            for ref_field, kind in (("secretRef", "Secret"), ("configMapRef", "ConfigMap")):
                ref = ef.get(ref_field)
                if ref and not ref.get("optional") and index.get(kind, namespace, ref.get("name")) is None:
                    problems.add(cw, f"envFrom: no {kind} '{ref.get('name')}' in namespace {namespace}")
        # Mounts name a volume (or a claim template); no path twice.
        paths = set()
        for m in c.get("volumeMounts") or []:
            vname = m.get("name")
            used.add(vname)
            if vname not in pod.volumes and vname not in pod.claim_templates:
                problems.add(cw, f"volumeMount '{vname}' names no volume of the pod"
                                 + (" or volumeClaimTemplate" if doc.kind == "StatefulSet" else ""))
            if m.get("mountPath") in paths:
                problems.add(cw, f"mountPath {m.get('mountPath')} is mounted twice")
            paths.add(m.get("mountPath"))
        check_files(pod, c, cw, index, namespace, problems)
    for v in pod.volumes:
        if v not in used:
            problems.add(where, f"volume '{v}' is mounted by no container")
    for t in pod.claim_templates:
        if t not in used:
            problems.add(where, f"volumeClaimTemplate '{t}' is mounted by no container")


def check_key_ref(where, what, kind, name, key, optional, index, namespace, problems):
    obj = index.get(kind, namespace, name)
    if obj is None:
        if not optional:
            problems.add(where, f"{what}: no {kind} '{name}' in namespace {namespace}")
        return
    if key is not None and key not in object_keys(obj) and not optional:
        problems.add(where, f"{what}: {kind} '{name}' has no key '{key}' (keys: {sorted(object_keys(obj))})")


def check_volume_refs(where, volume, index, namespace, problems):
    name = volume.get("name")
    sources = []
    if "secret" in volume:
        s = volume["secret"]
        sources.append(("Secret", s.get("secretName"), s.get("items"), s.get("optional", False)))
    if "configMap" in volume:
        s = volume["configMap"]
        sources.append(("ConfigMap", s.get("name"), s.get("items"), s.get("optional", False)))
    for src in ((volume.get("projected") or {}).get("sources") or []):
        if "secret" in src:
            s = src["secret"]
            sources.append(("Secret", s.get("name"), s.get("items"), s.get("optional", False)))
        if "configMap" in src:
            s = src["configMap"]
            sources.append(("ConfigMap", s.get("name"), s.get("items"), s.get("optional", False)))
    for kind, oname, items, optional in sources:
        for item in items or [{"key": None}]:
            check_key_ref(where, f"volume {name}", kind, oname, item.get("key"), optional, index, namespace, problems)
    claim = volume.get("persistentVolumeClaim")
    if claim and index.get("PersistentVolumeClaim", namespace, claim.get("claimName")) is None:
        problems.add(where, f"volume {name}: no PersistentVolumeClaim '{claim.get('claimName')}' in namespace "
                            f"{namespace}")


def files_of_volume(volume, index, namespace):
    """{relative path: (kind, object name, key)} of a secret/configMap/projected volume;
    None for other volumes (their content is not known here)."""
    out = {}
    srcs = []
    if volume is None:
        return None
    if "secret" in volume:
        srcs.append(("Secret", volume["secret"].get("secretName"), volume["secret"].get("items")))
    elif "configMap" in volume:
        srcs.append(("ConfigMap", volume["configMap"].get("name"), volume["configMap"].get("items")))
    elif "projected" in volume:
        for s in (volume["projected"].get("sources") or []):
            if "secret" in s:
                srcs.append(("Secret", s["secret"].get("name"), s["secret"].get("items")))
            if "configMap" in s:
                srcs.append(("ConfigMap", s["configMap"].get("name"), s["configMap"].get("items")))
    else:
        return None
    for kind, name, items in srcs:
        obj = index.get(kind, namespace, name)
        if items:
            for it in items:
                out[it.get("path")] = (kind, name, it.get("key"))
        elif obj is not None:
            for key in object_keys(obj):
                out[key] = (kind, name, key)
    return out


def check_files(pod, container, cw, index, namespace, problems):
    line = command_line(container)
    read_only_root = ((container.get("securityContext") or {}).get("readOnlyRootFilesystem")) is True
    wanted = [(flag, v) for flag in FILE_FLAGS for v in flag_values(line, flag)]
    for name in FILE_ENV:
        value, _ = env_value(container, name)
        if value:
            wanted.append((name, value))
    for what, path in wanted:
        if not path.startswith("/"):
            problems.add(cw, f"{what} {path}: use an absolute path in a mounted volume")
            continue
        found = pod.mount_for(container, path)
        if found is None:
            problems.add(cw, f"{what} {path}: no volume is mounted there")
            continue
        _, volume, rel = found
        files = files_of_volume(volume, index, namespace)
        if files is not None and rel not in files:
            problems.add(cw, f"{what} {path}: the volume mounted there holds no '{rel}' (it holds {sorted(files)})")
    for flag in DATA_FLAGS:
        for path in flag_values(line, flag):
            found = pod.mount_for(container, path) if path.startswith("/") else None
            persistent = flag in ("--data", "--reports")
            if found is None:
                if persistent or read_only_root:
                    problems.add(cw, f"{flag} {path}: no volume is mounted there"
                                     + ("" if persistent else " (the root file system is read-only)"))
                continue
            mount, volume, _ = found
            if mount.get("readOnly") or (volume is not None and files_of_volume(volume, index, namespace) is not None):
                problems.add(cw, f"{flag} {path}: the volume mounted there is read-only")
            if persistent and volume is not None and "emptyDir" in volume:
                problems.add(cw, f"{flag} {path}: an emptyDir does not keep its content across restarts")


def service_ports(svc):
    return [p for p in ((svc.data.get("spec") or {}).get("ports") or []) if isinstance(p, dict)]


def resolve_service(host, index, namespace):
    """The Service a host name of cluster DNS names, or None."""
    parts = host.split(".")
    if len(parts) == 1:
        return index.get("Service", namespace, parts[0])
    if len(parts) == 2 or parts[2:] in (["svc"], ["svc", "cluster", "local"]):
        return index.get("Service", parts[1], parts[0])
    return None


def check_cross(docs, index, problems):
    namespaces = {d.name for d in index.all("Namespace")}
    pods = []
    seen = {}
    for d in docs:
        key = (d.kind, d.namespace, d.name)
        if key in seen:
            problems.add(d.where(), f"defined twice (also {seen[key]})")
        seen[key] = d.where()
        meta = d.data.get("metadata") or {}
        name = str(meta.get("name", ""))
        pattern = DNS_LABEL if d.kind in ("Namespace", "Service") else DNS_SUBDOMAIN
        if not pattern.match(name):
            problems.add(d.where(), f"metadata.name '{name}' is not a valid {d.kind} name")
        check_labels(d.where(), meta.get("labels"), "metadata", problems)
        if d.kind in CLUSTER_SCOPED:
            if meta.get("namespace"):
                problems.add(d.where(), "a Namespace has no namespace")
        elif not meta.get("namespace"):
            problems.add(d.where(), "metadata.namespace is missing (it would land in the current context's)")
        elif namespaces and meta["namespace"] not in namespaces:
            problems.add(d.where(), f"namespace '{meta['namespace']}' is not one of the set's ({sorted(namespaces)})")
        template = pod_template(d)
        if d.kind in WORKLOADS:
            if not isinstance(template, dict):
                continue
            pods.append(PodContext(d, template))
            spec = d.data.get("spec") or {}
            if d.kind in ("Deployment", "StatefulSet", "DaemonSet"):
                match = ((spec.get("selector") or {}).get("matchLabels")) or {}
                labels = (template.get("metadata") or {}).get("labels") or {}
                if not match:
                    problems.add(d.where(), "spec.selector.matchLabels is empty")
                for k, v in match.items():
                    if labels.get(k) != v:
                        problems.add(d.where(), f"selector {k}={v} does not match the pod template's labels {labels}")
            if d.kind == "StatefulSet":
                svc = index.get("Service", d.namespace, spec.get("serviceName"))
                if svc is None:
                    problems.add(d.where(), f"serviceName '{spec.get('serviceName')}' names no Service")
                elif (svc.data.get("spec") or {}).get("clusterIP") != "None":
                    problems.add(d.where(), f"serviceName '{spec.get('serviceName')}' must be a headless Service "
                                            "(clusterIP: None)")
                for t in spec.get("volumeClaimTemplates") or []:
                    check_claim_spec(d.where(), (t or {}).get("spec") or {}, problems)
            if d.kind == "CronJob":
                schedule = str(spec.get("schedule", ""))
                if not cron_ok(schedule):
                    problems.add(d.where(), f"schedule '{schedule}' is not a valid cron expression")
                if spec.get("concurrencyPolicy", "Allow") not in ENUMS["concurrencyPolicy"]:
                    problems.add(d.where(), f"concurrencyPolicy '{spec.get('concurrencyPolicy')}' is not one of "
                                            f"{sorted(ENUMS['concurrencyPolicy'])}")
            if spec.get("podManagementPolicy", "OrderedReady") not in ENUMS["podManagementPolicy"]:
                problems.add(d.where(), f"podManagementPolicy '{spec.get('podManagementPolicy')}' is not valid")
        if d.kind == "PersistentVolumeClaim":
            check_claim_spec(d.where(), d.data.get("spec") or {}, problems)
    for pod in pods:
        check_pod(pod, index, problems, pod.doc.namespace)
    check_services(index, pods, problems)
    check_clients(index, pods, problems)
    check_autoscalers(index, problems)


def check_claim_spec(where, spec, problems):
    modes = spec.get("accessModes") or []
    if not modes:
        problems.add(where, "a volume claim needs accessModes")
    for m in modes:
        if m not in ACCESS_MODES:
            problems.add(where, f"access mode '{m}' is not one of {sorted(ACCESS_MODES)}")
    storage = ((spec.get("resources") or {}).get("requests") or {}).get("storage")
    if storage is None or quantity(storage) is None:
        problems.add(where, "a volume claim needs resources.requests.storage as a quantity")


def check_services(index, pods, problems):
    for svc in index.all("Service"):
        spec = svc.data.get("spec") or {}
        where = svc.where()
        if spec.get("type", "ClusterIP") not in SERVICE_TYPES:
            problems.add(where, f"type '{spec.get('type')}' is not one of {sorted(SERVICE_TYPES)}")
        selector = spec.get("selector") or {}
        ports = service_ports(svc)
        if not ports:
            problems.add(where, "a Service needs ports")
        names = [p.get("name") for p in ports]
        if len(ports) > 1 and (None in names or len(set(names)) != len(names)):
            problems.add(where, "the ports of a Service with several ports need distinct names")
        if not selector:
            problems.add(where, "no selector: the Service would select no pod")
            continue
        selected = [p for p in pods if p.doc.namespace == svc.namespace
                    and all(p.labels.get(k) == v for k, v in selector.items())]
        if not selected:
            problems.add(where, f"selector {selector} matches no pod template in namespace {svc.namespace}")
            continue
        for p in ports:
            target = p.get("targetPort", p.get("port"))
            for pod in selected:
                cports = [cp for c in containers(pod.spec) for cp in (c.get("ports") or [])]
                if isinstance(target, str):
                    ok = any(cp.get("name") == target for cp in cports)
                else:
                    ok = any(cp.get("containerPort") == target for cp in cports)
                if not ok:
                    problems.add(where, f"port {p.get('name') or p.get('port')}: targetPort {target!r} is not a "
                                        f"container port of {pod.doc.kind}/{pod.doc.name}")


def auth_config_of(pod, container, index):
    """The parsed --auth-config of a sorterd container, from its ConfigMap/Secret; or None."""
    for path in flag_values(command_line(container), "--auth-config"):
        found = pod.mount_for(container, path)
        if not found:
            return None
        files = files_of_volume(found[1], index, pod.doc.namespace) or {}
        if found[2] not in files:
            return None
        kind, name, key = files[found[2]]
        obj = index.get(kind, pod.doc.namespace, name)
        text = object_value(obj, key) if obj else None
        if text is None:
            return None
        try:
            return json.loads(text)
        except ValueError as e:
            return {"__error__": f"{kind} {name} key {key} is not JSON: {e}"}
    return None


def secret_text(index, namespace, value_from):
    ref = (value_from or {}).get("secretKeyRef")
    if not ref:
        return None
    obj = index.get("Secret", namespace, ref.get("name"))
    return object_value(obj, ref.get("key")) if obj else None


AUTH_KEYS = {"tenants": {"name", "tokenSha256", "token_sha256", "quotas"},
             "workers": {"name", "tokenSha256", "token_sha256"}}


def check_auth_config(where, config, problems):
    if "__error__" in config:
        problems.add(where, config["__error__"])
        return
    unknown = set(config) - set(AUTH_KEYS)
    if unknown:
        problems.add(where, f"auth config: unknown fields {sorted(unknown)}")
    if not config.get("tenants"):
        problems.add(where, "auth config: at least one tenant is needed")
    for section, keys in AUTH_KEYS.items():
        for i, entry in enumerate(config.get(section) or []):
            extra = set(entry) - keys
            if extra:
                problems.add(where, f"auth config: {section}[{i}]: unknown fields {sorted(extra)}")
            hashes = entry.get("tokenSha256", entry.get("token_sha256"))
            for h in (hashes if isinstance(hashes, list) else [hashes]):
                if not isinstance(h, str) or not re.fullmatch(r"[0-9a-f]{64}", h):
                    problems.add(where, f"auth config: {section}[{i}]: token hash {h!r} is not 64 lowercase hex digits")


def hashes(config, section):
    out = set()
    for entry in config.get(section) or []:
        h = entry.get("tokenSha256", entry.get("token_sha256"))
        out |= set(h if isinstance(h, list) else [h])
    return out


def check_clients(index, pods, problems):
    """sorterd: one replica; its clients (--server / SORTER_SERVER) reach one of its
    Services' ports, with TLS if it serves TLS and with a known token if it has auth."""
    servers = []  # (pod, container, tls, auth config or None)
    for pod in pods:
        for c in containers(pod.spec):
            if is_sorterd(c):
                replicas = (pod.doc.data.get("spec") or {}).get("replicas", 1)
                if pod.doc.kind not in ("StatefulSet", "Deployment") or replicas != 1:
                    problems.add(pod.doc.where(), "sorterd must run as exactly one replica (replicas: 1): the job "
                                                  "store has one writer")
                if pod.doc.kind == "Deployment":
                    problems.add(pod.doc.where(), "sorterd belongs in a StatefulSet (its volume follows the pod)")
                line = command_line(c)
                config = auth_config_of(pod, c, index)
                if config is not None:
                    check_auth_config(pod.doc.where(), config, problems)
                servers.append((pod, c, bool(flag_values(line, "--tls-cert")), config))
    for hpa in index.all("HorizontalPodAutoscaler"):
        ref = (hpa.data.get("spec") or {}).get("scaleTargetRef") or {}
        for pod, _, _, _ in servers:
            if ref.get("kind") == pod.doc.kind and ref.get("name") == pod.doc.name:
                problems.add(hpa.where(), "sorterd must not be autoscaled (one writer of the job store)")
    for pod in pods:
        for c in containers(pod.spec):
            if is_sorterd(c):
                continue
            cw = f"{pod.doc.where()} container {c.get('name')}"
            line = command_line(c)
            targets = [("--server", v) for v in flag_values(line, "--server")]
            value, _ = env_value(c, "SORTER_SERVER")
            if value:
                targets.append(("SORTER_SERVER", value))
            for what, target in targets:
                host, sep, port = target.rpartition(":")
                if not sep or not port.isdigit():
                    problems.add(cw, f"{what} {target}: must be HOST:PORT")
                    continue
                svc = resolve_service(host, index, pod.doc.namespace)
                if svc is None:
                    problems.add(cw, f"{what} {target}: '{host}' is not the DNS name of a Service of the set")
                    continue
                if int(port) not in [p.get("port") for p in service_ports(svc)]:
                    problems.add(cw, f"{what} {target}: Service {svc.name} has no port {port} "
                                     f"(ports: {[p.get('port') for p in service_ports(svc)]})")
                selector = (svc.data.get("spec") or {}).get("selector") or {}
                behind = [s for s in servers if s[0].doc.namespace == svc.namespace and selector
                          and all(s[0].labels.get(k) == v for k, v in selector.items())]
                for _, _, tls, config in behind:
                    uses_tls = bool(flag_values(line, "--tls-ca")) or "--tls" in line or env_value(c, "SORTER_TLS_CA")[0]
                    if tls and not uses_tls:
                        problems.add(cw, f"{what} {target}: sorterd serves TLS, but this client connects without it "
                                         "(--tls-ca or SORTER_TLS_CA)")
                    if config is None or "__error__" in config:
                        continue
                    worker = line[:1] == ["sorter-worker"] or "sorter-worker" in str(c.get("image", ""))
                    var = "SORTER_WORKER_TOKEN" if worker else "SORTER_TOKEN"
                    _, value_from = env_value(c, var)
                    has_token = value_from is not None or env_value(c, var)[0] or flag_values(line, "--token") \
                        or flag_values(line, "--token-file")
                    if not has_token:
                        problems.add(cw, f"{what} {target}: sorterd has --auth-config, but this client sends no token "
                                         f"({var})")
                        continue
                    token = secret_text(index, pod.doc.namespace, value_from)
                    if token is not None:
                        section = "workers" if worker else "tenants"
                        if hashlib.sha256(token.encode("utf-8")).hexdigest() not in hashes(config, section):
                            problems.add(cw, f"{var}: the token in the Secret is not one of the auth config's "
                                             f"{section} (its SHA-256 is not listed)")


def check_autoscalers(index, problems):
    for hpa in index.all("HorizontalPodAutoscaler"):
        spec = hpa.data.get("spec") or {}
        ref = spec.get("scaleTargetRef") or {}
        target = index.get(ref.get("kind"), hpa.namespace, ref.get("name"))
        if target is None:
            problems.add(hpa.where(), f"scaleTargetRef {ref.get('kind')}/{ref.get('name')} is not in the set")
            continue
        if spec.get("minReplicas", 1) > spec.get("maxReplicas", 0):
            problems.add(hpa.where(), "minReplicas exceeds maxReplicas")
        if "targetCPUUtilizationPercentage" in spec:
            template = pod_template(target) or {}
            for c in containers(template.get("spec") or {}):
                if ((c.get("resources") or {}).get("requests") or {}).get("cpu") is None:
                    problems.add(hpa.where(), f"container {c.get('name')} of {target.kind}/{target.name} has no CPU "
                                              "request, which CPU utilization is measured against")


def check_kustomizations(paths, problems):
    for path in paths:
        if os.path.basename(path) not in ("kustomization.yaml", "kustomization.yml"):
            continue
        folder = os.path.dirname(path)
        with open(path, encoding="utf-8") as f:
            k = yaml.safe_load(f) or {}
        listed = set(k.get("resources") or [])
        present = {n for n in os.listdir(folder) if n.endswith((".yaml", ".yml"))
                   and n not in ("kustomization.yaml", "kustomization.yml")}
        for n in sorted(present - listed):
            problems.add(path, f"resources: {n} of this folder is not listed")
        for n in sorted(listed - present):
            if not os.path.exists(os.path.join(folder, n)):
                problems.add(path, f"resources: {n} does not exist")


def load(paths, problems):
    files = []
    for p in paths:
        if os.path.isdir(p):
            files += sorted(os.path.join(p, n) for n in os.listdir(p) if n.endswith((".yaml", ".yml")))
        else:
            files.append(p)
    docs, kustomizations = [], []
    for path in files:
        if os.path.basename(path) in ("kustomization.yaml", "kustomization.yml"):
            kustomizations.append(path)
            continue
        try:
            with open(path, encoding="utf-8") as f:
                for i, data in enumerate(yaml.safe_load_all(f)):
                    if data is not None:
                        docs.append(Doc(path, i, data))
        except (OSError, yaml.YAMLError) as e:
            problems.add(path, f"cannot read: {e}")
    return docs, kustomizations


def validate_documents(docs, problems):
    """Schema and cross-checks of parsed documents; the cross-checks run on the objects
    that passed the schema."""
    good = [d for d in docs if check_schema(d, problems)]
    check_cross(good, Index(good), problems)
    return good


# ---- compose ------------------------------------------------------------------------------

def compose_command_line(service):
    out = []
    for field in ("entrypoint", "command"):
        v = service.get(field)
        if isinstance(v, str):
            out += v.split()
        elif isinstance(v, list):
            out += [str(a) for a in v]
    return out


def validate_compose(path, problems, require_cli=False):
    cli = shutil.which("docker-compose")
    if cli:
        run = subprocess.run([cli, "-f", path, "config", "-q"], capture_output=True, text=True)
        if run.returncode != 0:
            problems.add(path, "docker-compose config: " + (run.stderr.strip() or run.stdout.strip()))
    elif require_cli:
        problems.add(path, "docker-compose is not installed (scripts/bootstrap.sh installs Debian's)")
    try:
        with open(path, encoding="utf-8") as f:
            compose = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        problems.add(path, f"cannot read: {e}")
        return
    services = compose.get("services") or {}
    secrets = compose.get("secrets") or {}
    volumes = compose.get("volumes") or {}
    server_port, server_tls, server_auth, server = None, False, False, None
    for name, s in services.items():
        line = compose_command_line(s)
        image = str(s.get("image", ""))
        target = (s.get("build") or {}).get("target") if isinstance(s.get("build"), dict) else None
        if target == "server" or "sorter-server" in image:
            server = name
            ports = flag_values(line, "--port")
            server_port = int(ports[0]) if ports and ports[0].isdigit() else 50051
            server_tls = bool(flag_values(line, "--tls-cert"))
            server_auth = bool(flag_values(line, "--auth-config"))
    if server is None:
        problems.add(path, "no sorterd service (build target server or image sorter-server)")
    for name, s in services.items():
        where = f"{path} service {name}"
        listed = []
        for ref in s.get("secrets") or []:
            sname = ref if isinstance(ref, str) else ref.get("source")
            listed.append(ref if isinstance(ref, str) else ref.get("target", sname))
            if sname not in secrets:
                problems.add(where, f"secret '{sname}' is not defined under secrets:")
            elif "file" in secrets[sname] and not os.path.isabs(secrets[sname]["file"]):
                pass  # made by docker/make-dev-secrets.sh; not part of the repository
        for v in s.get("volumes") or []:
            source = v.split(":", 1)[0] if isinstance(v, str) else v.get("source")
            if source and not source.startswith((".", "/", "~")) and source not in volumes:
                problems.add(where, f"volume '{source}' is not defined under volumes:")
        for dep in (s.get("depends_on") or {}):
            if dep not in services:
                problems.add(where, f"depends_on '{dep}' is not a service")
        line = compose_command_line(s)
        env = s.get("environment") or {}
        if isinstance(env, list):
            env = dict(e.split("=", 1) if "=" in e else (e, "") for e in env)
        files = [(f, v) for f in FILE_FLAGS for v in flag_values(line, f)]
        files += [(e, env[e]) for e in FILE_ENV if env.get(e)]
        for what, value in files:
            if value.startswith("/run/secrets/") and value[len("/run/secrets/"):] not in listed:
                problems.add(where, f"{what} {value}: the service does not list the secret "
                                    f"'{value[len('/run/secrets/'):]}'")
        replicas = (s.get("deploy") or {}).get("replicas")
        if replicas is not None and (not _is_int(replicas) or replicas < 0):
            problems.add(where, f"deploy.replicas {replicas!r} must be a whole number")
        if name == server:
            if replicas not in (None, 1):
                problems.add(where, "sorterd must run as one replica")
            continue
        targets = [("--server", v) for v in flag_values(line, "--server")]
        if env.get("SORTER_SERVER"):
            targets.append(("SORTER_SERVER", env["SORTER_SERVER"]))
        for what, target in targets:
            host, sep, port = str(target).rpartition(":")
            if host != server or not port.isdigit() or int(port) != server_port:
                problems.add(where, f"{what} {target}: must be {server}:{server_port} (the sorterd service)")
            if server_tls and not (flag_values(line, "--tls-ca") or "--tls" in line or env.get("SORTER_TLS_CA")):
                problems.add(where, f"{what} {target}: sorterd serves TLS, but this client connects without it")
            if server_auth and not (flag_values(line, "--token-file") or flag_values(line, "--token")
                                    or env.get("SORTER_TOKEN") or env.get("SORTER_WORKER_TOKEN")
                                    or any("_token" in str(x) for x in line)):
                problems.add(where, f"{what} {target}: sorterd has --auth-config, but this client sends no token")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("paths", nargs="*", help="manifest folders or files")
    p.add_argument("--compose", action="append", default=[], help="a compose file to check")
    p.add_argument("--require-compose-cli", action="store_true", help="fail when docker-compose is not installed")
    args = p.parse_args(argv)
    if not args.paths and not args.compose:
        p.error("nothing to validate")
    if k8s is None and args.paths:
        print("error: python3-kubernetes is not installed (scripts/bootstrap.sh installs it)", file=sys.stderr)
        return 2
    problems = Problems()
    docs, kustomizations = load(args.paths, problems)
    good = validate_documents(docs, problems)
    check_kustomizations(kustomizations, problems)
    for c in args.compose:
        validate_compose(c, problems, args.require_compose_cli)
    for item in problems.items:
        print("FAIL:", item)
    kinds = {}
    for d in good:
        kinds[d.kind] = kinds.get(d.kind, 0) + 1
    summary = ", ".join(f"{n} {k}" for k, n in sorted(kinds.items()))
    print(f"{len(docs)} objects ({summary}); {len(args.compose)} compose file(s); "
          f"{len(problems.items)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
