"""Builds the package with its sorter.v1 stubs (pyproject.toml holds the metadata).

The stubs (sorter/v1/*_pb2.py, *_pb2_grpc.py) are generated into the build tree from the
protos beside this checkout (../../proto) with protoc and grpc_python_plugin, the same tools
and command as clients/python/CMakeLists.txt; the wheel then ships them next to
sorter_client. A build without those tools or protos stops with the reason.
"""
import glob
import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO_ROOT = os.path.normpath(os.path.join(HERE, "..", "..", "proto"))


class BuildPyWithStubs(build_py):
    def run(self):
        super().run()
        protos = sorted(glob.glob(os.path.join(PROTO_ROOT, "sorter", "v1", "*.proto")))
        if not protos:
            raise RuntimeError(f"no protos in {PROTO_ROOT}/sorter/v1: build from a checkout of the sorter repository")
        protoc, plugin = shutil.which("protoc"), shutil.which("grpc_python_plugin")
        if not protoc or not plugin:
            raise RuntimeError("protoc and grpc_python_plugin are needed (Debian: protobuf-compiler, "
                               "protobuf-compiler-grpc; scripts/bootstrap.sh installs them)")
        out = os.path.abspath(self.build_lib)
        subprocess.run([protoc, "-I", PROTO_ROOT, f"--python_out={out}", f"--grpc_out={out}",
                        f"--plugin=protoc-gen-grpc={plugin}", *protos], check=True)
        for package in ("sorter", os.path.join("sorter", "v1")):
            init = os.path.join(out, package, "__init__.py")
            if not os.path.exists(init):
                open(init, "w").close()


setup(cmdclass={"build_py": BuildPyWithStubs})
