"""A sorterd process for scripts and tests: its own data folder, free ports, stopped with
SIGTERM. Reads the LISTENING lines sorterd prints on stdout (server/main.cc): grpc, http
(with http=True) and metrics (when extra_args hold --metrics-port). `stderr` is where its
log lines go (a file object, subprocess.PIPE, or None to inherit)."""
import signal
import subprocess
import threading


class LocalServer:
    def __init__(self, sorterd, data_dir, workers=1, http=True, extra_args=(), stderr=None, env=None):
        self.sorterd, self.data_dir, self.workers, self.http = sorterd, data_dir, workers, http
        self.extra_args = list(extra_args)
        self.stderr, self.env = stderr, env
        self.metrics = "--metrics-port" in self.extra_args
        self.grpc_address = None
        self.http_address = None
        self.metrics_address = None
        self._proc = None

    def _have_lines(self):
        return (self.grpc_address is not None and (not self.http or self.http_address is not None)
                and (not self.metrics or self.metrics_address is not None))

    @property
    def pid(self):
        return self._proc.pid if self._proc is not None else None

    def start(self, timeout=20.0):
        args = [self.sorterd, "--data", self.data_dir, "--port", "0", "--workers", str(self.workers)]
        if self.http:
            args += ["--http-port", "0"]
        self._proc = subprocess.Popen(args + self.extra_args, stdout=subprocess.PIPE, stderr=self.stderr,
                                      env=self.env, text=True)
        # A thread reads the lines: select() on the pipe would miss a line already taken
        # into the file object's buffer together with the one before it.
        reader = threading.Thread(target=self._read_listening_lines, daemon=True)
        reader.start()
        reader.join(timeout)
        if not self._have_lines():
            self.stop()
            raise RuntimeError(f"sorterd did not print its LISTENING line(s) within {timeout} s")
        return self

    def _read_listening_lines(self):
        for line in self._proc.stdout:
            if line.startswith("LISTENING grpc="):
                self.grpc_address = line.split("=", 1)[1].strip()
            elif line.startswith("LISTENING http="):
                self.http_address = line.split("=", 1)[1].strip()
            elif line.startswith("LISTENING metrics="):
                self.metrics_address = line.split("=", 1)[1].strip()
            if self._have_lines():
                return

    def stop(self, timeout=20.0):
        """SIGTERM, then waits; returns sorterd's exit status (0 = clean)."""
        if self._proc is None:
            return 0
        if self._proc.poll() is None:
            self._proc.send_signal(signal.SIGTERM)
            try:
                self._proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
        code = self._proc.returncode
        self._proc.stdout.close()
        self._proc = None
        return code

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()

