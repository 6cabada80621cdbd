"""A network namespace of the benchmark's own, with only loopback (up, multicast on), removed on
exit: the DDS traffic of a measured run cannot leave the host, and the kernel's UDP counters
(/proc/net/snmp) inside it count that run alone. Programs are started in it directly
(`ip netns exec NAME PROGRAM ARGS...`), never through a shell."""
import contextlib
import itertools
import os
import shutil
import subprocess

AVAILABLE = os.geteuid() == 0 and shutil.which("ip") is not None
_serial = itertools.count()


@contextlib.contextmanager
def private_netns(tag):
    """Yields the argv prefix that runs a program inside a fresh namespace, or [] where namespaces
    are not available (not root, no iproute2): the caller then runs on the host's network."""
    if not AVAILABLE:
        yield []
        return
    name = "fdir-%s-%d-%d" % (tag, os.getpid(), next(_serial))
    subprocess.run(["ip", "netns", "add", name], check=True)
    try:
        for args in (["link", "set", "lo", "up"], ["link", "set", "lo", "multicast", "on"]):
            subprocess.run(["ip", "netns", "exec", name, "ip"] + args, check=True)
        yield ["ip", "netns", "exec", name]
    finally:
        subprocess.run(["ip", "netns", "del", name])
