"""Access to the nodes, with real node processes: mutual TLS (a throwaway CA made here
with openssl) and user-password from the settings; loopback only by default."""

from __future__ import annotations

import dataclasses
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from teachbot.nodes.bus import Bus, NodeUnavailable
from teachbot.nodes.launch import settings_env

pytestmark = pytest.mark.timeout(120)


def _openssl(*args: str) -> None:
    subprocess.run(["openssl", *args], check=True, capture_output=True, timeout=30)


def _ca(d: Path, name: str) -> None:
    _openssl("req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
             "-nodes", "-days", "1", "-subj", f"/CN={name}", "-keyout", str(d / f"{name}.key"),
             "-out", str(d / f"{name}.pem"), "-addext", "basicConstraints=critical,CA:TRUE",
             "-addext", "keyUsage=critical,keyCertSign")


def _leaf(d: Path, name: str, ca: str) -> None:
    _openssl("req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
             "-subj", f"/CN={name}", "-keyout", str(d / f"{name}.key"),
             "-out", str(d / f"{name}.csr"))
    (d / f"{name}.ext").write_text("subjectAltName=IP:127.0.0.1,DNS:localhost\n"
                                   "basicConstraints=CA:FALSE\n"
                                   "extendedKeyUsage=serverAuth,clientAuth\n")
    _openssl("x509", "-req", "-in", str(d / f"{name}.csr"), "-CA", str(d / f"{ca}.pem"),
             "-CAkey", str(d / f"{ca}.key"), "-CAcreateserial", "-days", "1",
             "-out", str(d / f"{name}.pem"), "-extfile", str(d / f"{name}.ext"))


def _tls(settings, d: Path, ca: str, leaf: str):
    return dataclasses.replace(settings, tls_root_ca=str(d / f"{ca}.pem"),
                               tls_cert=str(d / f"{leaf}.pem"), tls_key=str(d / f"{leaf}.key"))


def _speech_node(settings) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "teachbot.nodes", "speech", "--mute"],
                            env=settings_env(settings), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


def _refused(settings) -> bool:
    with Bus(settings) as stranger:
        try:
            stranger.call("speech", "say", "let me in", timeout=1.0)
        except NodeUnavailable:
            return True
    return False


@pytest.mark.parametrize("access", ["tls", "user_password"])
def test_a_locked_node_serves_friends_and_refuses_strangers(tmp_path, node_settings, access):
    if access == "tls":
        _ca(tmp_path, "ca")
        _leaf(tmp_path, "robot", "ca")
        _ca(tmp_path, "other")
        _leaf(tmp_path, "stranger", "other")
        locked = _tls(node_settings, tmp_path, "ca", "robot")
        strangers = [
            node_settings,  # plain tcp to the same port: no TLS at all
            _tls(node_settings, tmp_path, "other", "stranger"),  # another CA altogether
            _tls(node_settings, tmp_path, "ca", "stranger"),  # trusts the node, no cert of ours
        ]
        assert locked.endpoint_of("speech").startswith("tls/127.0.0.1:")
    else:
        locked = dataclasses.replace(node_settings, user="robot", password="s3cret")
        strangers = [node_settings, dataclasses.replace(locked, password="guess")]
    proc = _speech_node(locked)
    try:
        with Bus(locked) as friend:
            assert not friend.wait_for(["speech"], timeout=30), proc.stderr
            assert friend.call("speech", "say", "hello")["said"] == 1
            refused = [_refused(s) for s in strangers]
            assert friend.call("speech", "say", "still here")["said"] == 2  # no stranger got in
        assert refused == [True] * len(strangers)
    finally:
        proc.terminate()
        assert proc.wait(timeout=20) == 0


def _outside_address() -> str | None:
    """This machine's address on its default route, if it has one besides loopback."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("10.255.255.255", 1))
            address = s.getsockname()[0]
        except OSError:
            return None
    return None if address.startswith("127.") else address


def test_nodes_listen_on_loopback_only_by_default(node_settings):
    proc = _speech_node(node_settings)
    port = node_settings.port_of("speech")
    try:
        with Bus(node_settings) as friend:
            assert not friend.wait_for(["speech"], timeout=30)
        with socket.create_connection(("127.0.0.1", port), timeout=2):
            pass  # reachable here
        outside = _outside_address()
        if outside is not None:  # not reachable on the machine's own network address
            with pytest.raises(OSError), socket.create_connection((outside, port), timeout=2):
                pass
        assert node_settings.endpoint_of("speech") == f"tcp/127.0.0.1:{port}"
        assert node_settings.multicast_scouting is False
    finally:
        proc.terminate()
        assert proc.wait(timeout=20) == 0
