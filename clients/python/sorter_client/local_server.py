"""A sorterd process for scripts and tests: its own data folder, free ports, stopped with
SIGTERM. Reads the LISTENING lines sorterd prints on stdout (server/main.cc)."""
import signal
import subprocess
import threading


class LocalServer:
    def __init__(self, sorterd, data_dir, workers=1, http=True, extra_args=()):
        self.sorterd, self.data_dir, self.workers, self.http = sorterd, data_dir, workers, http
        self.extra_args = list(extra_args)
        self.grpc_address = None
        self.http_address = None
        self._proc = None

    def start(self, timeout=20.0):
        args = [self.sorterd, "--data", self.data_dir, "--port", "0", "--workers", str(self.workers)]
        if self.http:
            args += ["--http-port", "0"]
        self._proc = subprocess.Popen(args + self.extra_args, stdout=subprocess.PIPE, text=True)
        # A thread reads the lines: select() on the pipe would miss a line already taken
        # into the file object's buffer together with the one before it.
        reader = threading.Thread(target=self._read_listening_lines, daemon=True)
        reader.start()
        reader.join(timeout)
        if self.grpc_address is None or (self.http and self.http_address is None):
            self.stop()
            raise RuntimeError(f"sorterd did not print its LISTENING line(s) within {timeout} s")
        return self

    def _read_listening_lines(self):
        for line in self._proc.stdout:
            if line.startswith("LISTENING grpc="):
                self.grpc_address = line.split("=", 1)[1].strip()
            elif line.startswith("LISTENING http="):
                self.http_address = line.split("=", 1)[1].strip()
            if self.grpc_address is not None and (not self.http or self.http_address is not None):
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

