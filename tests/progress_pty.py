"""Runs cfcert under a pseudo-terminal and prints what it wrote, escapes as
repr: progress_pty.py CFCERT ARGS... (the test greps the output)."""
import os
import pty
import sys

pid, fd = pty.fork()
if pid == 0:
    os.environ["TERM"] = "xterm"
    os.execv(sys.argv[1], sys.argv[1:])
out = b""
while True:
    try:
        chunk = os.read(fd, 65536)
    except OSError:
        break
    if not chunk:
        break
    out += chunk
_, status = os.waitpid(pid, 0)
print(repr(out.decode("utf-8", "replace")))
sys.exit(os.waitstatus_to_exitcode(status))
