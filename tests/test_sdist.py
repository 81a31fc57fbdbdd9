"""The UR5 meshes' archive: fetched as a file from a fake package index on 127.0.0.1,
pinned by its sha256, a bad cache deleted and fetched again, every failure one line, and
``make demo`` going on with the procedural shells when the meshes cannot be had."""

from __future__ import annotations

import gzip
import hashlib
import http.server
import io
import json
import os
import socket
import subprocess
import sys
import tarfile
import threading
from pathlib import Path

import pytest

from rotclone_sim.authoring import sdist, ur5_description
from rotclone_sim.authoring.sdist import FetchError, fetch
from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]
NAME = "rtb-data-1.0.1.tar.gz"
READ_ONLY = "/proc/rotclone-test"
"""A folder nobody can create files in, root included."""


def _archive() -> bytes:
    """A small tar.gz standing in for the archive; the same bytes in every process (gzip's
    time stamp 0), so the tests' ids agree across pytest-xdist workers."""
    buffer = io.BytesIO()
    with (
        gzip.GzipFile(fileobj=buffer, mode="wb", mtime=0) as gz,
        tarfile.open(fileobj=gz, mode="w") as tar,
    ):
        data = b"<robot/>"
        info = tarfile.TarInfo("rtb-data-1.0.1/README")
        info.size = len(data)
        tar.addfile(info, io.BytesIO(data))
    return buffer.getvalue()


ARCHIVE = _archive()
SHA = hashlib.sha256(ARCHIVE).hexdigest()


class FakeIndex:
    """A simple-API index on 127.0.0.1: ``pages`` maps a path to (bytes, content type);
    ``requests`` lists the paths asked for."""

    def __init__(self) -> None:
        self.pages: dict[str, tuple[bytes, str]] = {}
        self.requests: list[str] = []
        index = self

        class Handler(http.server.BaseHTTPRequestHandler):
            def do_GET(self) -> None:  # noqa: N802
                index.requests.append(self.path)
                body, kind = index.pages.get(self.path, (b"not found", ""))
                self.send_response(200 if kind else 404)
                self.send_header("Content-Type", kind or "text/plain")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def log_message(self, *args) -> None:
                pass

        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}/simple"
        threading.Thread(target=self.server.serve_forever, daemon=True).start()

    def serve(self, archive: bytes = ARCHIVE, json_api: bool = False) -> None:
        link = f"../../files/{NAME}#sha256={hashlib.sha256(archive).hexdigest()}"
        if json_api:
            page = json.dumps({"files": [{"filename": NAME, "url": link}]}).encode()
            self.pages["/simple/rtb-data/"] = (page, "application/vnd.pypi.simple.v1+json")
        else:
            page = f"<html><body><a href='{link}'>{NAME}</a></body></html>".encode()
            self.pages["/simple/rtb-data/"] = (page, "text/html")
        self.pages[f"/files/{NAME}"] = (archive, "application/octet-stream")


@pytest.fixture
def index(monkeypatch):
    fake = FakeIndex()
    monkeypatch.setenv("PIP_INDEX_URL", fake.url)
    yield fake
    fake.server.shutdown()


def _dead_index() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"http://127.0.0.1:{port}/simple"  # nothing listens there now


@pytest.mark.parametrize("json_api", [False, True])
def test_the_archive_is_fetched_as_a_file_and_checked(index, tmp_path, json_api):
    index.serve(json_api=json_api)
    path = fetch(tmp_path, "rtb-data", NAME, SHA)
    assert path == tmp_path / NAME and path.read_bytes() == ARCHIVE
    assert index.requests == ["/simple/rtb-data/", f"/files/{NAME}"]
    assert fetch(tmp_path, "rtb-data", NAME, SHA) == path  # the cache, checked, is reused
    assert len(index.requests) == 2


def test_an_archive_of_another_hash_is_not_kept(index, tmp_path):
    index.serve(archive=ARCHIVE[:-10])  # a cut download
    with pytest.raises(FetchError) as caught:
        fetch(tmp_path, "rtb-data", NAME, SHA)
    message = str(caught.value)
    assert f"{NAME}: sha256 " in message and f"is not the pinned {SHA}; nothing was kept" in message
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("cached", [ARCHIVE[:100], b"garbage"], ids=["cut", "foreign"])
def test_a_bad_cached_archive_is_deleted_and_fetched_again(index, tmp_path, capsys, cached):
    (tmp_path / NAME).write_bytes(cached)
    index.serve()
    assert fetch(tmp_path, "rtb-data", NAME, SHA).read_bytes() == ARCHIVE
    err = capsys.readouterr().err
    assert err == (
        f"{tmp_path / NAME}: not the pinned archive (sha256 differs: cut or foreign); "
        "deleted, fetching it again\n"
    )


def test_failures_of_the_index_are_one_line(index, tmp_path, monkeypatch):
    with pytest.raises(FetchError, match=r"/simple/rtb-data/: HTTP 404"):
        fetch(tmp_path, "rtb-data", NAME, SHA)
    index.pages["/simple/rtb-data/"] = (b"<a href='other-1.0.tar.gz'>x</a>", "text/html")
    with pytest.raises(FetchError, match=rf"rtb-data/: lists no {NAME} \(1 files\)"):
        fetch(tmp_path, "rtb-data", NAME, SHA)
    monkeypatch.setenv("PIP_INDEX_URL", _dead_index())
    with pytest.raises(FetchError, match=r"cannot reach the package index .*PIP_INDEX_URL"):
        fetch(tmp_path, "rtb-data", NAME, SHA)


def test_a_read_only_folder_is_refused_before_any_download(index, tmp_path):
    index.serve()
    with pytest.raises(FetchError, match=f"download folder {READ_ONLY}: cannot write there"):
        fetch(Path(READ_ONLY), "rtb-data", NAME, SHA)
    with pytest.raises(FetchError, match=f"mesh cache {READ_ONLY}/ur5: cannot write there"):
        ur5_description.build_cache(tmp_path, Path(READ_ONLY) / "ur5")
    assert index.requests == []


def test_a_garbage_archive_is_one_line(tmp_path):
    archive = tmp_path / NAME
    archive.write_bytes(b"\x1f\x8b garbage")
    with pytest.raises(FetchError, match=f"{NAME}: not a readable rtb-data archive"):
        ur5_description.convert(archive, tmp_path / "cache")
    assert not (tmp_path / "cache" / "meshes.json").exists()


def test_the_archive_is_pinned(monkeypatch, tmp_path):
    assert len(ur5_description.ARCHIVE_SHA256) == 64
    seen = []
    monkeypatch.setattr(ur5_description, "fetch", lambda *args: seen.append(args) or args[0])
    ur5_description.download_archive(tmp_path)
    assert seen == [(tmp_path, "rtb-data", NAME, ur5_description.ARCHIVE_SHA256)]


def test_pip_index_url_is_honoured(monkeypatch):
    monkeypatch.setenv("PIP_INDEX_URL", "http://127.0.0.1:9/mirror/simple/")
    assert sdist.index_url() == "http://127.0.0.1:9/mirror/simple"


@pytest.mark.wheel
def test_make_demo_goes_on_with_the_shells_when_the_meshes_cannot_be_had(tmp_path):
    stamp = tmp_path / "stamp"
    stamp.write_text("")
    rotclone = f"{sys.executable} -m rotclone_sim.cli"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PIP_INDEX_URL": _dead_index()}
    env["HOME"] = str(tmp_path)  # the download folder ~/.cache/rotclone_sim: empty
    cmd = ["make", "-s", "ur5-meshes-or-shells", f"STAMP={stamp}", f"ROTCLONE={rotclone}"]
    cmd.append(f"UR5_MESHES={tmp_path / 'none' / 'meshes.json'}")
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=HANG_S)
    assert done.returncode == 0, done.stderr
    err = done.stderr.splitlines()
    assert len(err) == 1 and "cannot reach the package index" in err[0], done.stderr
    assert "Traceback" not in done.stderr and "CalledProcessError" not in done.stderr
    assert done.stdout == (
        "make demo: no real UR5 meshes (the line above says why); the UR5 wears its "
        "procedural shells\n"
    )
