"""Shared fixtures of the bridge tests: the repository's scenes and CLI,
and a Cyclone DDS configuration that keeps traffic on loopback."""

import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bridge"))

HYDRO = ROOT / "scenes" / "hydrostatic_2d.ini"
DAM = ROOT / "scenes" / "dam_break_2d.ini"


@pytest.fixture
def hydro():
    return HYDRO


@pytest.fixture
def dam():
    return DAM


@pytest.fixture
def cli():
    return ROOT / "sph"


@pytest.fixture
def loopback_dds(tmp_path, monkeypatch):
    """CYCLONEDDS_URI for loopback-only unicast discovery."""
    xml = tmp_path / "cyclonedds.xml"
    xml.write_text(
        "<CycloneDDS><Domain id='any'><General><Interfaces>"
        "<NetworkInterface name='lo'/></Interfaces>"
        "<AllowMulticast>false</AllowMulticast></General><Discovery><Peers>"
        "<Peer address='127.0.0.1'/></Peers>"
        "<ParticipantIndex>auto</ParticipantIndex>"
        "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>"
        "</Discovery></Domain></CycloneDDS>")
    monkeypatch.setenv("CYCLONEDDS_URI", xml.as_uri())
    return os.environ.copy()
