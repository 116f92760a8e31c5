"""``run_cli`` without paying Python's start-up and rocketsheet.cli's imports on every call.

A server process imports ``rocketsheet.cli`` once, as the console script does first, and then
forks one child per command. The child is a process of its own, as the console script's would
be: it takes the caller's arguments, working folder and environment, has its standard input
on /dev/null and its output in files the caller reads, and ends the way a Python script
ends (``SystemExit``'s code; an escaping exception prints its traceback and exits 1). What it
saves is the ~0.3 s of CPU the imports take, some 60 times a suite run.

Each test process (each pytest-xdist worker) starts its own server on first use. The server
reports each child's wall time and peak memory (test_hostile's bounds). Tests that signal or
kill the process start the console script themselves.
"""

from __future__ import annotations

import atexit
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

_SERVER = r"""
import json, os, sys, time
console_script = sys.argv[1]
sys.path[0] = os.path.dirname(console_script)             # as for the script, not the cwd
import rocketsheet.cli                                    # the console script's first import
requests, replies = os.fdopen(os.dup(0), "rb"), os.fdopen(os.dup(1), "w")
devnull = os.open(os.devnull, os.O_RDONLY)
os.dup2(devnull, 0)
os.close(devnull)
while True:
    line = requests.readline()
    if not line:
        sys.exit(0)
    req = json.loads(line)
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:                                          # the child: the command
        os.chdir(req["cwd"])
        os.environ.clear()
        os.environ.update(req["env"])
        for fd, path in ((1, req["out"]), (2, req["err"])):
            f = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
            os.dup2(f, fd)
            os.close(f)
        replies.close()
        requests.close()
        sys.argv = [console_script, *req["args"]]
        rocketsheet.cli.main()                            # SystemExit ends it as a script
        sys.exit(0)
    started = time.monotonic()
    deadline = started + req["timeout"]
    timed_out = False
    while True:
        done, status, usage = os.wait4(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, 9)
            _, status, usage = os.wait4(pid, 0)
            timed_out = True
            break
        time.sleep(0.002)
    replies.write(json.dumps({"rc": os.waitstatus_to_exitcode(status), "timed_out": timed_out,
                              "seconds": time.monotonic() - started,
                              "maxrss_kb": usage.ru_maxrss}) + "\n")
    replies.flush()
"""


class _Server:
    def __init__(self, console_script: str):
        self.pid_owner = os.getpid()
        self.proc = subprocess.Popen([sys.executable, "-c", _SERVER, console_script],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.dir = tempfile.TemporaryDirectory(prefix="rs-cli-")
        self.count = 0
        atexit.register(self.close)

    def run(self, args, cwd, timeout) -> subprocess.CompletedProcess:
        # files of this command alone: a process an earlier command left behind (a
        # LibreOffice, a worker being killed) cannot write into this command's output
        self.count += 1
        out = Path(self.dir.name) / f"out{self.count}"
        err = Path(self.dir.name) / f"err{self.count}"
        req = {"args": [str(a) for a in args], "cwd": str(cwd or os.getcwd()),
               "env": dict(os.environ), "out": str(out), "err": str(err), "timeout": timeout}
        self.proc.stdin.write(json.dumps(req) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError("the CLI server has stopped")
        reply = json.loads(line)
        stdout, stderr = out.read_text(), err.read_text()
        out.unlink()
        err.unlink()
        if reply["timed_out"]:
            raise subprocess.TimeoutExpired(args, timeout, stdout, stderr)
        done = subprocess.CompletedProcess(args, reply["rc"], stdout, stderr)
        done.seconds, done.maxrss_kb = reply["seconds"], reply["maxrss_kb"]
        return done

    def close(self) -> None:
        if os.getpid() != self.pid_owner or self.proc.poll() is not None:
            return
        self.proc.stdin.close()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc.stdout.close()
        self.dir.cleanup()


_server: _Server | None = None


def close() -> None:
    """Stop this process's server (and wait for it: its CPU time is counted as ours)."""
    global _server
    if _server is not None:
        _server.close()
        _server = None


def run(console_script: str, args, cwd=None, timeout: float = 300
        ) -> subprocess.CompletedProcess:
    """The console script's result for ``args``, run by a child of the server; also its wall
    time (``.seconds``) and peak memory (``.maxrss_kb``: os.wait4's rusage, the child and the
    workers it waited for)."""
    global _server
    if _server is None or _server.proc.poll() is not None or _server.pid_owner != os.getpid():
        _server = _Server(console_script)
    return _server.run(args, cwd, timeout)
