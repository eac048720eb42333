#!/usr/bin/python3
"""tests/deploy/validate_manifests.py on the repository's docker/k8s and docker/compose.yaml
(they pass), and on deliberately broken copies: each rule of the validator must fire on
the breakage it is for, so a passing run means something.

    /usr/bin/python3 tests/deploy/validate_manifests_test.py [REPO]
"""
import copy
import hashlib
import os
import subprocess
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import validate_manifests as vm  # noqa: E402

REPO = os.environ.get("SORTER_REPO") or os.path.abspath(os.path.join(HERE, "..", ".."))
K8S = os.path.join(REPO, "docker", "k8s")
COMPOSE = os.path.join(REPO, "docker", "compose.yaml")


def load_k8s():
    problems = vm.Problems()
    docs, _ = vm.load([K8S], problems)
    assert not problems, problems.items
    return docs


def find(docs, kind, name):
    for d in docs:
        if d.kind == kind and d.name == name:
            return d
    raise KeyError(f"{kind}/{name}")


def container(doc, name=None):
    template = vm.pod_template(doc)
    cs = template["spec"]["containers"]
    return cs[0] if name is None else next(c for c in cs if c["name"] == name)


class RepositoryManifests(unittest.TestCase):
    def test_the_repository_manifests_pass(self):
        docs = load_k8s()
        problems = vm.Problems()
        good = vm.validate_documents(docs, problems)
        self.assertEqual(problems.items, [])
        kinds = {d.kind for d in good}
        for kind in ("Namespace", "Secret", "ConfigMap", "Service", "StatefulSet", "Deployment", "CronJob",
                     "HorizontalPodAutoscaler", "PersistentVolumeClaim"):
            self.assertIn(kind, kinds)

    def test_the_command_line_passes_on_the_repository_and_fails_on_a_broken_file(self):
        ok = subprocess.run([sys.executable, os.path.join(HERE, "validate_manifests.py"), K8S, "--compose", COMPOSE],
                            capture_output=True, text=True)
        self.assertEqual(ok.returncode, 0, ok.stdout + ok.stderr)
        with tempfile.TemporaryDirectory() as tmp:
            docs = [copy.deepcopy(d.data) for d in load_k8s()]
            for d in docs:
                if d["kind"] == "Deployment":
                    d["spec"]["replica"] = 3  # misspelt replicas
            with open(os.path.join(tmp, "all.yaml"), "w", encoding="utf-8") as f:
                yaml.safe_dump_all(docs, f)
            bad = subprocess.run([sys.executable, os.path.join(HERE, "validate_manifests.py"), tmp],
                                 capture_output=True, text=True)
        self.assertEqual(bad.returncode, 1, bad.stdout + bad.stderr)
        self.assertIn("unknown field 'replica'", bad.stdout)
        self.assertIn("did you mean 'replicas'", bad.stdout)


    @unittest.skipUnless(vm.shutil.which("kubectl"), "kubectl is not installed (not a Debian package of this project)")
    def test_kubectl_kustomize_builds_the_same_objects_offline(self):
        run = subprocess.run(["kubectl", "kustomize", K8S], capture_output=True, text=True, timeout=120)
        self.assertEqual(run.returncode, 0, run.stderr)
        built = sorted((d["kind"], d["metadata"]["name"]) for d in yaml.safe_load_all(run.stdout) if d)
        self.assertEqual(built, sorted((d.kind, d.name) for d in load_k8s()))


class BrokenManifests(unittest.TestCase):
    """Each test breaks one thing in a copy of docker/k8s and expects that problem."""

    def setUp(self):
        self.docs = load_k8s()

    def problems(self):
        problems = vm.Problems()
        vm.validate_documents(self.docs, problems)
        return "\n".join(problems.items)

    def assertProblem(self, text):
        found = self.problems()
        self.assertIn(text, found)

    def test_schema_unknown_field(self):
        container(find(self.docs, "StatefulSet", "sorterd"))["livenesProbe"] = {}
        self.assertProblem("unknown field 'livenesProbe' in V1Container (did you mean 'livenessProbe'?)")

    def test_schema_wrong_type(self):
        find(self.docs, "Deployment", "sorter-worker").data["spec"]["replicas"] = "2"
        self.assertProblem(".spec.replicas: must be an integer, got str '2'")

    def test_schema_unquoted_number_where_a_string_belongs(self):
        env = container(find(self.docs, "CronJob", "nightly-sweep"))["env"]
        env.append({"name": "SORTER_RETRIES", "value": 3})
        self.assertProblem("must be a string, got int 3 (quote it)")

    def test_schema_missing_required_field(self):
        del find(self.docs, "Deployment", "sorter-worker").data["spec"]["selector"]
        self.assertProblem("missing required field 'selector' of V1DeploymentSpec")
        self.docs = load_k8s()
        del container(find(self.docs, "StatefulSet", "sorterd"))["name"]
        self.assertProblem("missing required field 'name' of V1Container")

    def test_unknown_kind(self):
        find(self.docs, "CronJob", "nightly-sweep").data["apiVersion"] = "batch/v1beta2"
        self.assertProblem("unknown apiVersion/kind batch/v1beta2 CronJob")

    def test_service_selector_matches_no_pod(self):
        find(self.docs, "Service", "sorterd").data["spec"]["selector"] = {"app.kubernetes.io/name": "sorter-d"}
        self.assertProblem("matches no pod template")

    def test_service_target_port_is_no_container_port(self):
        find(self.docs, "Service", "sorterd").data["spec"]["ports"][1]["targetPort"] = "htttp"
        self.assertProblem("targetPort 'htttp' is not a container port of StatefulSet/sorterd")

    def test_workload_selector_does_not_match_its_template(self):
        find(self.docs, "Deployment", "sorter-worker").data["spec"]["selector"]["matchLabels"] = {"app": "other"}
        self.assertProblem("does not match the pod template's labels")

    def test_statefulset_needs_a_headless_governing_service(self):
        find(self.docs, "StatefulSet", "sorterd").data["spec"]["serviceName"] = "sorterd"
        self.assertProblem("must be a headless Service")
        find(self.docs, "StatefulSet", "sorterd").data["spec"]["serviceName"] = "nope"
        self.assertProblem("serviceName 'nope' names no Service")

    def test_missing_secret_and_key(self):
        env = container(find(self.docs, "Deployment", "sorter-worker"))["env"]
        env[0]["valueFrom"]["secretKeyRef"]["key"] = "wroker-token"
        self.assertProblem("Secret 'sorter-tokens' has no key 'wroker-token'")
        self.docs = [d for d in load_k8s() if not (d.kind == "Secret" and d.name == "sorter-tls")]
        self.assertProblem("no Secret 'sorter-tls' in namespace sorter")

    def test_missing_configmap_and_pvc(self):
        self.docs = [d for d in self.docs if d.kind not in ("ConfigMap", "PersistentVolumeClaim")]
        found = self.problems()
        self.assertIn("no ConfigMap 'sorter-auth' in namespace sorter", found)
        self.assertIn("no PersistentVolumeClaim 'nightly-reports' in namespace sorter", found)

    def test_mount_of_an_undefined_volume(self):
        container(find(self.docs, "StatefulSet", "sorterd"))["volumeMounts"][0]["name"] = "date"
        self.assertProblem("volumeMount 'date' names no volume of the pod or volumeClaimTemplate")

    def test_probe_port_is_not_a_port_of_the_container(self):
        container(find(self.docs, "StatefulSet", "sorterd"))["readinessProbe"]["httpGet"]["port"] = "metric"
        self.assertProblem("readinessProbe.httpGet.port 'metric' is not a port name of the container")
        self.docs = load_k8s()
        container(find(self.docs, "StatefulSet", "sorterd"))["livenessProbe"]["httpGet"]["port"] = 9091
        self.assertProblem("livenessProbe.httpGet.port 9091 is not a containerPort of the container")

    def test_resources_are_required_and_requests_within_limits(self):
        c = container(find(self.docs, "Deployment", "sorter-worker"))
        del c["resources"]["limits"]["memory"]
        c["resources"]["requests"]["cpu"] = "3"
        found = self.problems()
        self.assertIn("resources.limits.memory is missing", found)
        self.assertIn("resources.requests.cpu 3 exceeds the limit 2", found)

    def test_worker_server_must_name_the_service_and_its_port(self):
        c = container(find(self.docs, "Deployment", "sorter-worker"))
        c["args"][0] = "--server=sorter.sorter.svc:50051"
        self.assertProblem("'sorter.sorter.svc' is not the DNS name of a Service of the set")
        c["args"][0] = "--server=sorterd.sorter.svc:50052"
        self.assertProblem("Service sorterd has no port 50052")

    def test_worker_without_tls_or_token_against_a_tls_auth_server(self):
        c = container(find(self.docs, "Deployment", "sorter-worker"))
        c["args"] = [a for a in c["args"] if not a.startswith("--tls-ca")]
        c["env"] = [e for e in c["env"] if e["name"] != "SORTER_WORKER_TOKEN"]
        found = self.problems()
        self.assertIn("sorterd serves TLS, but this client connects without it", found)
        self.assertIn("sorterd has --auth-config, but this client sends no token (SORTER_WORKER_TOKEN)", found)

    def test_token_must_hash_to_the_auth_config(self):
        secret = find(self.docs, "Secret", "sorter-tokens")
        secret.data["stringData"]["worker-token"] = "rotated-but-not-in-the-config"
        self.assertProblem("SORTER_WORKER_TOKEN: the token in the Secret is not one of the auth config's workers")
        # Rotating both together passes.
        cm = find(self.docs, "ConfigMap", "sorter-auth")
        old = hashlib.sha256(b"placeholder-worker-token-replace-me").hexdigest()
        new = hashlib.sha256(b"rotated-but-not-in-the-config").hexdigest()
        cm.data["data"]["auth.json"] = cm.data["data"]["auth.json"].replace(old, new)
        self.assertEqual(self.problems(), "")

    def test_file_flags_must_name_a_key_of_a_mounted_volume(self):
        c = container(find(self.docs, "StatefulSet", "sorterd"))
        c["args"] = [a.replace("--tls-key=/etc/sorter/tls/tls.key", "--tls-key=/etc/sorter/tls/server.key")
                     for a in c["args"]]
        self.assertProblem("--tls-key /etc/sorter/tls/server.key: the volume mounted there holds no 'server.key'")
        c["args"].append("--tls-client-ca=/etc/sorter/ca/ca.crt")
        self.assertProblem("--tls-client-ca /etc/sorter/ca/ca.crt: no volume is mounted there")

    def test_sorterd_runs_as_one_replica_and_is_not_autoscaled(self):
        find(self.docs, "StatefulSet", "sorterd").data["spec"]["replicas"] = 2
        self.assertProblem("sorterd must run as exactly one replica")
        self.docs = load_k8s()
        find(self.docs, "HorizontalPodAutoscaler", "sorter-worker").data["spec"]["scaleTargetRef"] = {
            "apiVersion": "apps/v1", "kind": "StatefulSet", "name": "sorterd"}
        self.assertProblem("sorterd must not be autoscaled")

    def test_hpa_target_must_exist(self):
        find(self.docs, "HorizontalPodAutoscaler", "sorter-worker").data["spec"]["scaleTargetRef"]["name"] = "w"
        self.assertProblem("scaleTargetRef Deployment/w is not in the set")

    def test_cron_schedule(self):
        spec = find(self.docs, "CronJob", "nightly-sweep").data["spec"]
        for bad in ("0 25 * * *", "0 2 * *", "every night", "*/0 * * * *"):
            spec["schedule"] = bad
            self.assertProblem(f"schedule '{bad}' is not a valid cron expression")
        for good in ("0 2 * * *", "*/15 1-5 * jan-mar mon,fri", "@daily"):
            self.assertTrue(vm.cron_ok(good), good)

    def test_namespace_and_names(self):
        find(self.docs, "Deployment", "sorter-worker").data["metadata"]["namespace"] = "default"
        self.assertProblem("namespace 'default' is not one of the set's")
        del find(self.docs, "Deployment", "sorter-worker").data["metadata"]["namespace"]
        self.assertProblem("metadata.namespace is missing")
        self.docs = load_k8s()
        find(self.docs, "Service", "sorterd").data["metadata"]["name"] = "Sorterd"
        self.assertProblem("metadata.name 'Sorterd' is not a valid Service name")

    def test_image_needs_a_fixed_tag(self):
        container(find(self.docs, "Deployment", "sorter-worker"))["image"] = "sorter-worker:latest"
        self.assertProblem("has no fixed tag")

    def test_kustomization_lists_every_manifest(self):
        with tempfile.TemporaryDirectory() as tmp:
            for n in os.listdir(K8S):
                with open(os.path.join(K8S, n), encoding="utf-8") as src, \
                        open(os.path.join(tmp, n), "w", encoding="utf-8") as dst:
                    dst.write(src.read())
            with open(os.path.join(tmp, "extra.yaml"), "w", encoding="utf-8") as f:
                f.write("apiVersion: v1\nkind: Namespace\nmetadata:\n  name: extra\n")
            problems = vm.Problems()
            vm.check_kustomizations([os.path.join(tmp, "kustomization.yaml")], problems)
        self.assertIn("resources: extra.yaml of this folder is not listed", "\n".join(problems.items))


class Compose(unittest.TestCase):
    def check(self, compose):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "compose.yaml")
            with open(path, "w", encoding="utf-8") as f:
                yaml.safe_dump(compose, f)
            problems = vm.Problems()
            vm.validate_compose(path, problems)
        return "\n".join(problems.items)

    def setUp(self):
        with open(COMPOSE, encoding="utf-8") as f:
            self.compose = yaml.safe_load(f)

    def test_the_repository_compose_file_passes(self):
        problems = vm.Problems()
        vm.validate_compose(COMPOSE, problems)
        self.assertEqual(problems.items, [])
        self.assertGreaterEqual(self.compose["services"]["worker"]["deploy"]["replicas"], 1)

    def test_worker_must_reach_the_sorterd_service(self):
        self.compose["services"]["worker"]["command"][0] = "--server=sorterd:50052"
        self.assertIn("must be sorterd:50051", self.check(self.compose))

    def test_worker_needs_tls_and_its_secret(self):
        cmd = self.compose["services"]["worker"]["command"]
        self.compose["services"]["worker"]["command"] = [a for a in cmd if not a.startswith("--tls-ca")]
        self.assertIn("sorterd serves TLS, but this client connects without it", self.check(self.compose))
        self.setUp()
        self.compose["services"]["worker"]["secrets"] = ["ca_cert"]
        self.assertIn("does not list the secret 'worker_token'", self.check(self.compose))

    def test_undefined_secret_and_volume(self):
        del self.compose["secrets"]["server_key"]
        del self.compose["volumes"]["sorter-data"]
        found = self.check(self.compose)
        self.assertIn("secret 'server_key' is not defined", found)
        self.assertIn("volume 'sorter-data' is not defined", found)

    @unittest.skipUnless(vm.shutil.which("docker-compose"), "docker-compose is not installed")
    def test_docker_compose_config_rejects_an_unknown_option(self):
        self.compose["services"]["sorterd"]["stop_grace_perod"] = "30s"
        self.assertIn("Unsupported config option for services.sorterd: 'stop_grace_perod'", self.check(self.compose))


if __name__ == "__main__":
    unittest.main()
