"""The install as a user makes it: build the wheel, install it in a fresh virtual environment
outside the checkout, start ``scara-lab`` from there and use it.

Checks, against the installed command: health, a panel, a check, the key, a simulation, the
URDF and the page. Exits non-zero, with the reason, at the first that fails.
``python .ci/wheel_smoke.py`` (run by ``.ci/run``); it needs only the standard library.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
READY_TIMEOUT_S = 600.0


def run(*cmd: str | Path, cwd: Path) -> None:
    print("+", " ".join(map(str, cmd)), flush=True)
    subprocess.run([str(c) for c in cmd], cwd=cwd, check=True)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def request(url: str, body: object | None = None) -> tuple[int, bytes]:
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=120) as resp:
            return resp.status, resp.read()
    except urllib.error.HTTPError as err:
        return err.code, err.read()


def check(name: str, ok: bool, detail: object) -> None:
    print(f"{'ok  ' if ok else 'FAIL'} {name}", flush=True)
    if not ok:
        raise SystemExit(f"wheel smoke test: {name} failed: {detail!r:.300}")


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="scara-wheel-") as tmp:
        work = Path(tmp)
        run(sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", work / "dist", ROOT, cwd=work)
        wheels = sorted((work / "dist").glob("scara_lab-*.whl"))
        check("one wheel built", len(wheels) == 1, wheels)
        run(sys.executable, "-m", "venv", work / "venv", cwd=work)
        python = work / "venv" / "bin" / "python"
        run(python, "-m", "pip", "install", "-q", wheels[0], cwd=work)
        port = free_port()
        env = {**os.environ, "XDG_CACHE_HOME": str(work / "cache"), "PYTHONPATH": ""}
        server = subprocess.Popen(
            [str(work / "venv" / "bin" / "scara-lab"), "--port", str(port)],
            cwd=work,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        base = f"http://127.0.0.1:{port}"
        try:
            start = time.monotonic()
            status = 0
            while time.monotonic() - start < READY_TIMEOUT_S and server.poll() is None:
                try:
                    status, _ = request(base + "/api/health")
                except (urllib.error.URLError, ConnectionError):
                    status = 0
                if status == 200:
                    break
                time.sleep(0.5)
            ended = server.poll() is not None
            output = server.stdout.read() if ended and server.stdout else ""
            check("the installed scara-lab answers health 200", status == 200, output)
            print(f"     ready after {time.monotonic() - start:.1f} s", flush=True)

            imported = subprocess.run(
                [str(python), "-c", "import app, models, content; print(app.__file__)"],
                cwd=work,
                env=env,
                capture_output=True,
                text=True,
                check=True,
            ).stdout.strip()
            check("app is imported from the venv", str(work / "venv") in imported, imported)

            code, body = request(base + "/api/panels", {"q": [0.3, 0.5, 0.1, 0.2]})
            check("a panel", code == 200 and "A04" in json.loads(body), body)
            answer = {"question": "3b", "quantity": "G[2]", "answer": "-m3*g", "lang": "en"}
            code, body = request(base + "/api/check", answer)
            verdict = json.loads(body) if code == 200 else {}
            check("a check", verdict.get("verdict") == "right", body)
            code, body = request(base + "/key?lang=fr")
            check("the key", code == 200 and b"<math" in body, body[:200])
            sim = {"scenario": "free", "duration": 0.2, "samples": 21}
            code, body = request(base + "/api/simulate", sim)
            check("a simulation", code == 200 and len(json.loads(body)["t"]) == 21, body[:300])
            code, body = request(base + "/api/robot/urdf")
            check("the URDF", code == 200 and b"<robot" in body, body[:200])
            code, body = request(base + "/")
            check("the page", code == 200 and b"<script" in body and b"viser" in body, body[:200])
        finally:
            server.send_signal(signal.SIGTERM)
            try:
                server.wait(timeout=30)
            except subprocess.TimeoutExpired:
                server.kill()
    print("wheel smoke test: passed", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
