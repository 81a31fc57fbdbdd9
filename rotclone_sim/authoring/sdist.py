"""One source archive fetched from the package index as a file, pinned by its sha256, its
build code never run (``pip download`` of an sdist would build its metadata).

The index is the one pip is configured with: ``PIP_INDEX_URL``, else pip's
``global.index-url``, else PyPI's simple index. The project's page is read as the simple
API gives it (PEP 691 JSON, or the PEP 503 HTML links); the file is streamed into a
temporary file next to its place (``writer.atomic_path``), hashed on the way, and kept only
when its sha256 is the pinned one. A cached archive is checked the same way before use: a
cut or foreign one is deleted and fetched again, in one line on stderr. Every failure (no
index, no such file, a wrong hash, a folder that cannot be written) is one ``FetchError``
naming what it is about.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import urllib.error
import urllib.parse
import urllib.request
from html.parser import HTMLParser
from pathlib import Path

from rotclone_sim.errors import RotcloneError
from rotclone_sim.writer import atomic_path

DEFAULT_INDEX = "https://pypi.org/simple"
TIMEOUT_S = 60.0
"""How long a connection to the index may stay silent [s]."""
CHUNK = 1 << 20
ACCEPT = "application/vnd.pypi.simple.v1+json, text/html;q=0.1"


class FetchError(RotcloneError):
    """The archive cannot be had: the index cannot be reached or lacks it, its hash is not
    the pinned one, or its folder cannot be written (the message names which)."""


def index_url() -> str:
    """The package index pip uses: ``PIP_INDEX_URL``, pip's ``global.index-url``, or PyPI."""
    url = os.environ.get("PIP_INDEX_URL")
    if url:
        return url.rstrip("/")
    cmd = [sys.executable, "-m", "pip", "config", "get", "global.index-url"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return DEFAULT_INDEX
    url = done.stdout.strip() if done.returncode == 0 else ""
    return (url or DEFAULT_INDEX).rstrip("/")


def sha256_of(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while chunk := f.read(CHUNK):
            h.update(chunk)
    return h.hexdigest()


class _Links(HTMLParser):
    """The ``href`` of every ``<a>`` of a PEP 503 page."""

    def __init__(self) -> None:
        super().__init__()
        self.hrefs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list) -> None:
        href = dict(attrs).get("href")
        if tag == "a" and href:
            self.hrefs.append(href)


def _open(url: str, accept: str = "*/*"):
    """``url`` opened (a file: index's folder as its index.html); OSError when it cannot be."""
    parsed = urllib.parse.urlparse(url)
    if parsed.scheme == "file":
        path = Path(urllib.request.url2pathname(parsed.path))
        return open(path / "index.html" if path.is_dir() else path, "rb")
    request = urllib.request.Request(url, headers={"Accept": accept})
    return urllib.request.urlopen(request, timeout=TIMEOUT_S)


def file_url(index: str, project: str, filename: str) -> str:
    """The URL of ``filename`` on ``project``'s page of ``index``; FetchError when the page
    cannot be read or does not list it."""
    page = f"{index}/{project}/"
    fix = "check PIP_INDEX_URL and the network, or go on without: the UR5 keeps its shells"
    try:
        with _open(page, ACCEPT) as response:
            body = response.read(16 << 20)
            kind = getattr(response, "headers", {}).get("Content-Type", "") or ""
    except urllib.error.HTTPError as exc:
        raise FetchError(f"{page}: HTTP {exc.code} ({exc.reason}); {fix}") from None
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "reason", None) or exc
        raise FetchError(f"{page}: cannot reach the package index ({reason}); {fix}") from None
    hrefs = _file_links(body, kind)
    for href in hrefs:
        url = urllib.parse.urljoin(page, href)
        if Path(urllib.parse.urlparse(url).path).name == filename:
            return url.split("#", 1)[0]
    raise FetchError(f"{page}: lists no {filename} ({len(hrefs)} files); {fix}")


def _file_links(body: bytes, kind: str) -> list[str]:
    """The file links of a simple-API page (JSON or HTML)."""
    if "json" in kind:
        try:
            return [f["url"] for f in json.loads(body)["files"] if isinstance(f, dict)]
        except (ValueError, KeyError, TypeError):
            return []
    parser = _Links()
    parser.feed(body.decode("utf-8", "replace"))
    return parser.hrefs


def download(url: str, path: Path, sha256: str) -> Path:
    """Stream ``url`` into ``path`` (atomically), kept only when its sha256 is ``sha256``."""
    h, size = hashlib.sha256(), 0
    try:
        with atomic_path(path) as tmp, _open(url) as response, open(tmp, "wb") as f:
            while chunk := response.read(CHUNK):
                h.update(chunk)
                f.write(chunk)
                size += len(chunk)
            if h.hexdigest() != sha256:
                raise FetchError(
                    f"{url}: sha256 {h.hexdigest()} of its {size} bytes is not the pinned "
                    f"{sha256}; nothing was kept (a broken or foreign mirror)"
                )
    except FetchError:
        raise
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "reason", None) or exc
        raise FetchError(f"{url}: download failed after {size} bytes ({reason})") from None
    return path


def check_writable(folder: Path, what: str) -> None:
    """FetchError unless ``folder`` is, or can be created as, a folder that takes files
    (probed by creating one: root passes ``os.access`` everywhere)."""
    existing = Path(folder).absolute()
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent  # probed where it would be created, nothing made
    try:
        probe = existing / f".rotclone-probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise FetchError(
            f"{what} {folder}: cannot write there ({exc.strerror}); give a folder you can "
            "write (--download-dir) or fix its permissions"
        ) from None


def fetch(download_dir: Path, project: str, filename: str, sha256: str) -> Path:
    """``download_dir/filename``, checked against ``sha256`` (a bad copy deleted and
    fetched again, said in one line on stderr) or fetched from ``index_url()``."""
    path = Path(download_dir) / filename
    if path.is_file():
        if sha256_of(path) == sha256:
            return path
        print(
            f"{path}: not the pinned archive (sha256 differs: cut or foreign); deleted, "
            "fetching it again",
            file=sys.stderr,
        )
        path.unlink()
    check_writable(Path(download_dir), "download folder")
    Path(download_dir).mkdir(parents=True, exist_ok=True)
    return download(file_url(index_url(), project, filename), path, sha256)
