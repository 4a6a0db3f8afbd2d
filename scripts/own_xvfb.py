"""An X server of the caller's own for ParaView's rendering, without a display.

xvfb-run's readiness signal does not survive every test runner, so this starts Xvfb
(Debian xvfb) on a free display derived from the pid and waits until the server answers a
connection setup on its socket: the socket file exists before the server listens on it, and
on a busy machine a client started in that gap is refused ("bad X server connection").
  with own_display() as env: subprocess.run([...], env=env)
"""
import contextlib
import os
import socket
import struct
import subprocess
import time


def _answers(display):
    """True when the X server on `display` accepts a connection setup (X11 protocol 11.0)."""
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(5)
    try:
        s.connect(f"/tmp/.X11-unix/X{display}")
        # Byte order 'l' (little endian), protocol 11.0, no authorisation: 12 bytes.
        s.sendall(struct.pack("<BxHHHHxx", ord("l"), 11, 0, 0, 0))
        return s.recv(1) == b"\x01"  # 1: success (0: failed, 2: authenticate)
    except OSError:
        return False
    finally:
        s.close()


@contextlib.contextmanager
def own_display(timeout=120):
    display = 200 + os.getpid() % 500
    while os.path.exists(f"/tmp/.X{display}-lock"):
        display += 1
    # -noreset: by default Xvfb resets when its last client leaves, as the readiness probe
    # below does; a client connecting during that reset (slow on a loaded machine) is refused.
    xvfb = subprocess.Popen(["Xvfb", f":{display}", "-screen", "0", "1600x1200x24", "-nolisten", "tcp", "-noreset"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + timeout
        while not _answers(display):
            if xvfb.poll() is not None:
                raise RuntimeError(f"Xvfb :{display} exited with {xvfb.returncode} before it answered")
            if time.monotonic() > deadline:
                raise RuntimeError(f"Xvfb :{display} did not answer within {timeout} s")
            time.sleep(0.1)
        yield dict(os.environ, DISPLAY=f":{display}")
    finally:
        xvfb.terminate()
        xvfb.wait()
