"""Hosts of a small farm network on one machine: each host a Linux network
namespace (its own interfaces and address, no loopback shared with the
others) joined to a bridge, and a UTS namespace per process (its own
hostname). The test's process stays on the machine's side of the bridge,
as a pipeline's client machine would. Needs root and iproute2; `available()`
says whether this machine allows it."""
import os
import shutil
import subprocess


def _ip(*args, check=True):
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check)


def available() -> bool:
    if os.geteuid() != 0 or not shutil.which("ip") or not shutil.which("unshare"):
        return False
    probe = f"fwprobe{os.getpid() % 100000}"
    if _ip("netns", "add", probe, check=False).returncode != 0:
        return False
    _ip("netns", "del", probe, check=False)
    return True


class Network:
    """A bridge with the client at .254 and hosts at .1, .2, ... of a /24
    chosen from the process id (parallel runs do not collide)."""

    def __init__(self, hosts: list):
        tag = os.getpid() % 100000
        self.subnet = f"10.{200 + tag % 50}.{tag % 250}"
        self.bridge = f"fwbr{tag}"
        self.hosts = {}  # hostname -> (namespace, address)
        self._links = [self.bridge]
        try:
            self._add(hosts, tag)
        except subprocess.CalledProcessError:
            self.close()  # nothing of a half-built network is left behind
            raise

    def _add(self, hosts, tag):
        _ip("link", "add", self.bridge, "type", "bridge")
        _ip("addr", "add", f"{self.subnet}.254/24", "dev", self.bridge)
        _ip("link", "set", self.bridge, "up")
        for k, name in enumerate(hosts, start=1):
            ns, veth, peer = f"fw{tag}n{k}", f"fw{tag}v{k}", f"fw{tag}p{k}"
            _ip("netns", "add", ns)
            self.hosts[name] = (ns, f"{self.subnet}.{k}")
            _ip("link", "add", veth, "type", "veth", "peer", "name", peer)
            self._links.append(veth)
            _ip("link", "set", peer, "netns", ns)
            _ip("link", "set", veth, "master", self.bridge, "up")
            _ip("-n", ns, "addr", "add", f"{self.subnet}.{k}/24", "dev", peer)
            _ip("-n", ns, "link", "set", peer, "up")
            _ip("-n", ns, "link", "set", "lo", "up")

    def address(self, host: str) -> str:
        return self.hosts[host][1]

    def start(self, host: str, argv: list, **popen) -> subprocess.Popen:
        """argv on `host`: in its network namespace, under its hostname."""
        ns, _ = self.hosts[host]
        script = 'hostname "$0" && exec "$@"'
        return subprocess.Popen(["ip", "netns", "exec", ns, "unshare", "--uts", "sh", "-c",
                                 script, host, *argv], **popen)

    def close(self):
        for ns, _ in self.hosts.values():
            _ip("netns", "del", ns, check=False)
        for link in self._links:
            _ip("link", "del", link, check=False)
