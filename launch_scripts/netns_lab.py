"""A team spread over network namespaces, with lossy and delayed links, that the caller creates and
always removes (tests and benchmarks; root and iproute2 needed).

    with netns_lab.Lab(["sim_plant", "team_monitor", "auv_agent_0", ...], loss=0.1, delay=0.05) as lab:
        run_scenario ... --placement lab.placement_file

Layout: one namespace per process ("host"), each with only its own loopback and one veth; every
veth's other end is in a hub namespace, which routes every packet from a host through a TUN device
into a link emulator (this file's __main__, run inside the hub) and from there to the destination
host. The emulator drops each packet between two hosts of `impaired` (default: every host) with
probability `loss` and delivers the others `delay` seconds later (in order); packets to or from
another host pass at once. A team's impaired hosts are its vehicles: the plant stands for every
vehicle's own sensors and actuators, and its links for each vehicle's on-board bus. `discovery_delay` delays only the packets to even UDP
ports (the RTPS discovery ports of both vendors: 7400 + 250 d + 10 + 2 p) by that much: discovery
is slow while the data flows.

Why not tc netem: the kernel this runs on has no sch_netem (CONFIG_NET_SCH_NETEM is not set), and
delay cannot be had from nftables; a userspace delay line on a TUN works on any kernel with TUN.

A packet of a host can only leave through its veth, and the hub forwards it only through the
emulator: nothing goes to the machine's other interfaces. Names carry the pid of the creator, so
that two labs (two engineers, two tests) never collide. Leaves nothing behind: Lab.__exit__ (also on
an exception) kills the emulator and deletes every namespace, which deletes its veths.
"""
import contextlib
import fcntl
import heapq
import json
import os
import random
import select
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

AVAILABLE = os.geteuid() == 0 and os.path.exists("/dev/net/tun")
SUBNET = "10.213"  # host i: 10.213.i.2/24, its hub side 10.213.i.1
HUB_TABLE = "213"  # the hub's routing table that sends every packet from a host into the emulator


def _ip(*args, netns=None):
    argv = (["ip", "netns", "exec", netns] if netns else []) + ["ip"] + list(args)
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)


def _terminate(signum, _frame):
    raise KeyboardInterrupt("signal %d" % signum)


def link_counters(netns, device):
    """(rx packets, tx packets) of `device` in `netns`, from its sysfs statistics."""
    out = subprocess.run(["ip", "netns", "exec", netns, "ip", "-s", "-j", "link", "show", "dev", device],
                         check=True, capture_output=True, text=True).stdout
    stats = json.loads(out)[0]["stats64"]
    return stats["rx"]["packets"], stats["tx"]["packets"]


class Lab:
    """`names`: one host namespace per name (the placement's keys). loss in [0, 1), delays >= 0 s."""

    def __init__(self, names, loss=0.0, delay=0.0, discovery_delay=0.0, seed=1, impaired=None):
        if not AVAILABLE:
            raise RuntimeError("netns_lab needs root and /dev/net/tun")
        if not 0.0 <= loss < 1.0 or delay < 0.0 or discovery_delay < 0.0 or not names or len(names) > 250:
            raise ValueError("netns_lab: loss %r, delay %r, discovery_delay %r, %d hosts" % (loss, delay, discovery_delay, len(names)))
        self.names = list(names)
        self.impaired = list(self.names if impaired is None else impaired)
        if not set(self.impaired) <= set(self.names):
            raise ValueError("netns_lab: impaired hosts %s are not hosts" % sorted(set(self.impaired) - set(self.names)))
        self.loss, self.delay, self.discovery_delay, self.seed = loss, delay, discovery_delay, seed
        tag = "%d" % os.getpid()
        self.hub = "fdirlab%s-hub" % tag
        self.netns = {name: "fdirlab%s-%d" % (tag, i + 1) for i, name in enumerate(self.names)}
        self.address = {name: "%s.%d.2" % (SUBNET, i + 1) for i, name in enumerate(self.names)}
        self.created = []
        self.emulator = None
        self.folder = None
        self.placement_file = None
        self.emulator_stats = None
        self.tun_dropped = None  # packets the hub could not queue for the emulator

    def __enter__(self):
        # SIGTERM (a test runner's timeout, kill) ends the caller through this lab's cleanup too:
        # Python's default would exit without running it and leave the namespaces behind.
        self._previous_sigterm = None
        if threading.current_thread() is threading.main_thread():
            self._previous_sigterm = signal.signal(signal.SIGTERM, _terminate)
        try:
            self._create()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc):
        self.close()
        if self._previous_sigterm is not None:
            signal.signal(signal.SIGTERM, self._previous_sigterm)
        return False

    def _create(self):
        self.folder = tempfile.mkdtemp(prefix="fdirlab-")
        for ns in [self.hub] + list(self.netns.values()):
            subprocess.run(["ip", "netns", "add", ns], check=True)
            self.created.append(ns)
            _ip("link", "set", "lo", "up", netns=ns)
        stats = os.path.join(self.folder, "emulator.json")
        self.emulator = subprocess.Popen(
            ["ip", "netns", "exec", self.hub, sys.executable, os.path.abspath(__file__), "--tun", "fdirtun",
             "--loss", repr(self.loss), "--delay", repr(self.delay), "--discovery-delay", repr(self.discovery_delay),
             "--seed", str(self.seed), "--stats", stats, "--impaired", ",".join(self.address[n] for n in self.impaired)],
            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, text=True)
        if self.emulator.stdout.readline().strip() != "ready":
            raise RuntimeError("netns_lab: the link emulator did not start")
        # The hub queues packets for the emulator in the TUN's transmit queue (500 by default): the
        # discovery bursts of a starting team (each participant probes every peer's ports) overflow
        # it, and a lost SPDP announcement costs a whole announcement period. Make it long.
        _ip("link", "set", "fdirtun", "txqueuelen", "100000", netns=self.hub)
        _ip("link", "set", "fdirtun", "up", netns=self.hub)
        _ip("route", "add", "default", "dev", "fdirtun", "table", HUB_TABLE, netns=self.hub)
        for i, name in enumerate(self.names):
            ns, hub_dev, host_dev = self.netns[name], "h%d" % (i + 1), "eth0"
            _ip("link", "add", hub_dev, "netns", self.hub, "type", "veth", "peer", "name", host_dev, "netns", ns)
            _ip("addr", "add", "%s.%d.1/24" % (SUBNET, i + 1), "dev", hub_dev, netns=self.hub)
            _ip("link", "set", hub_dev, "up", netns=self.hub)
            _ip("rule", "add", "iif", hub_dev, "lookup", HUB_TABLE, netns=self.hub)
            _ip("addr", "add", self.address[name] + "/24", "dev", host_dev, netns=ns)
            _ip("link", "set", host_dev, "up", netns=ns)
            _ip("link", "set", host_dev, "multicast", "off", netns=ns)
            _ip("route", "add", SUBNET + ".0.0/16", "via", "%s.%d.1" % (SUBNET, i + 1), netns=ns)
        self.placement_file = os.path.join(self.folder, "placement.json")
        with open(self.placement_file, "w") as f:
            json.dump({name: {"netns": self.netns[name], "interface": self.address[name],
                              "peers": [a for n, a in self.address.items() if n != name]}
                       for name in self.names}, f, indent=1)

    def counters(self, name):
        """(rx, tx) packets of the host's veth and of its loopback."""
        return link_counters(self.netns[name], "eth0"), link_counters(self.netns[name], "lo")

    def close(self):
        if self.emulator is not None and self.created:
            try:
                out = subprocess.run(["ip", "netns", "exec", self.hub, "ip", "-s", "-j", "link", "show", "dev", "fdirtun"],
                                     capture_output=True, text=True).stdout
                self.tun_dropped = json.loads(out)[0]["stats64"]["tx"]["dropped"]
            except (ValueError, KeyError, IndexError):
                pass
        if self.emulator is not None and self.emulator.poll() is None:
            self.emulator.terminate()
            try:
                self.emulator.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.emulator.kill()
                self.emulator.wait()
        if self.folder and os.path.exists(os.path.join(self.folder, "emulator.json")):
            with open(os.path.join(self.folder, "emulator.json")) as f:
                self.emulator_stats = json.load(f)
        for ns in reversed(self.created):
            subprocess.run(["ip", "netns", "del", ns], stderr=subprocess.DEVNULL)
        self.created = []
        if self.folder:
            for entry in os.listdir(self.folder):
                os.remove(os.path.join(self.folder, entry))
            os.rmdir(self.folder)
            self.folder = None


def leftovers():
    """Namespaces of this process's labs that still exist (none after every Lab closed)."""
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.startswith("fdirlab%d-" % os.getpid())]


# ---- the link emulator (runs inside the hub namespace) ----

TUNSETIFF = 0x400454CA
IFF_TUN, IFF_NO_PI = 0x0001, 0x1000


def _is_discovery(packet):
    """An IPv4 UDP datagram to an even port (RTPS metatraffic; user data goes to odd ports)."""
    if len(packet) < 28 or packet[0] >> 4 != 4 or packet[9] != 17:
        return False
    header = (packet[0] & 0x0F) * 4
    return len(packet) >= header + 4 and struct.unpack_from("!H", packet, header + 2)[0] % 2 == 0


def emulate(argv):
    import argparse
    p = argparse.ArgumentParser(prog="netns_lab")
    p.add_argument("--tun", required=True)
    p.add_argument("--loss", type=float, default=0.0)
    p.add_argument("--delay", type=float, default=0.0)
    p.add_argument("--discovery-delay", type=float, default=0.0)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--stats", required=True)
    p.add_argument("--impaired", default="", help="comma-separated IPv4 addresses")
    args = p.parse_args(argv)
    impaired = {socket.inet_aton(a) for a in args.impaired.split(",") if a}
    for key in ("net/ipv4/ip_forward", "net/ipv4/conf/all/rp_filter", "net/ipv4/conf/default/rp_filter"):
        with open("/proc/sys/" + key, "w") as f:
            f.write("1" if key.endswith("ip_forward") else "0")
    fd = os.open("/dev/net/tun", os.O_RDWR)
    fcntl.ioctl(fd, TUNSETIFF, struct.pack("16sH", args.tun.encode(), IFF_TUN | IFF_NO_PI))
    with open("/proc/sys/net/ipv4/conf/%s/rp_filter" % args.tun, "w") as f:
        f.write("0")
    rng = random.Random(args.seed)
    queue, serial = [], 0
    stats = {"packets": 0, "impaired": 0, "dropped": 0, "delivered": 0, "discovery": 0}
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    print("ready", flush=True)
    while not stop:
        now = time.monotonic()
        while queue and queue[0][0] <= now:
            os.write(fd, heapq.heappop(queue)[2])
            stats["delivered"] += 1
        timeout = max(0.0, queue[0][0] - now) if queue else 0.2
        try:
            ready, _, _ = select.select([fd], [], [], timeout)
        except InterruptedError:
            continue
        if not ready:
            continue
        packet = os.read(fd, 65536)
        stats["packets"] += 1
        delay = 0.0
        if len(packet) >= 20 and packet[12:16] in impaired and packet[16:20] in impaired:
            stats["impaired"] += 1
            if rng.random() < args.loss:
                stats["dropped"] += 1
                continue
            delay = args.delay
        if args.discovery_delay > 0 and _is_discovery(packet):
            delay += args.discovery_delay
            stats["discovery"] += 1
        serial += 1
        heapq.heappush(queue, (time.monotonic() + delay, serial, packet))
    with open(args.stats, "w") as f:
        json.dump(stats, f)


if __name__ == "__main__":
    emulate(sys.argv[1:])
