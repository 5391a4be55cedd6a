"""The oracle cache: each answer of an oracle computed once, kept under a key of all it needs.

An oracle's answer (a renderer's image of a scene, a library's answer to a geometric question)
depends on four things only, which are the four parts of its key:

- ``call``: the adapter's method and its arguments as data (the scene with the meshes and
  texture images its files gave, the case's parameters), by :func:`data_digest`;
- ``adapter``: the source of the adapter's module and of every project module it imports,
  transitively (:func:`adapter_digest`);
- ``versions``: what the adapter's ``available()`` says (renderer, variant, GL version) and every
  installed distribution's name and version (:func:`versions_digest`);
- ``platform``: the machine, the C library, Python, and the system libraries the renderers load
  (Mesa's, LLVM's), each by real path, size and modification time (:func:`platform_digest`).

The reference is none of these: a change to the reference, or a planted mutant, finds every
oracle answer in the cache and pays for the reference's side alone. A call whose arguments are
not plain data (a renderer module, a live renderer object) or whose answer does not pickle is
not cached; an oracle's refusal (:class:`oracles.base.NotSupported`) is an answer and is cached
with its message; any other exception is not.

An entry is the SHA-256 of its payload followed by the pickled payload, which holds the four
parts again: it is used only when the checksum holds and every part equals the caller's. An
entry that fails either is removed and recomputed (the cache heals). Entries are written to a
temporary file and renamed into place, so concurrent workers never see half of one. The cache
lives in the work tree (``.cache/oracle``; ``CONFORMANCE_ORACLE_CACHE`` names another folder,
or ``off``) and is trimmed to :data:`MAX_BYTES`, least recently used first.

>>> import tempfile
>>> class Doubler:
...     name = "doubler"
...     def available(self):
...         return True, "doubler 1.0"
...     def double(self, x):
...         return 2 * x
>>> with tempfile.TemporaryDirectory() as folder:
...     cached = CachedOracle(Doubler(), OracleCache(Path(folder)))
...     first, second = cached.double(21), cached.double(21)
...     first, second, cached.counts()
(42, 42, {'hits': 1, 'misses': 1})
"""
from __future__ import annotations

import ast
import dataclasses
import enum
import functools
import hashlib
import importlib.util
import os
import pickle
import platform
import sys
import sysconfig
import tempfile
import time
import zlib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_DIR = ROOT / ".cache" / "oracle"
ENVIRONMENT = "CONFORMANCE_ORACLE_CACHE"
# A full run's answers take about 45 MB compressed (1,134 cases, 483 entries): 600 MB keeps
# those of a dozen adapter versions or platforms while bounding the work tree.
MAX_BYTES = 600 * 2 ** 20
# The entries' layout: part of every key, so that entries of another layout are not read
# (2: an answer keeps the seconds it took to compute).
FORMAT = 2
# Answers up to this size (pickled) are kept in their case's entry, larger ones in their own.
SMALL_BYTES = 64 * 2 ** 10
# Project packages whose modules an adapter may import: their source is part of its key.
_PROJECT_PACKAGES = ("oracles", "reference_impl", "conformance")
# System libraries under the renderers: Mesa (OSMesa, GL, EGL, gallium, DRI drivers), LLVM
# (llvmpipe's and Dr.Jit's JIT), and the C and C++ runtimes.
_PLATFORM_LIBRARIES = ("libOSMesa.so*", "libGL.so*", "libGLX_mesa.so*", "libEGL_mesa.so*",
                       "libgbm.so*", "libgallium*.so*", "libLLVM*.so*", "dri/*.so",
                       "libc.so.6", "libm.so.6", "libstdc++.so.6")


class Uncacheable(TypeError):
    """An argument that is not plain data (the call is made, not cached), or an adapter whose
    source cannot be read (it is not cached at all)."""


def data_digest(value) -> str:
    """SHA-256 of a value made of plain data, equal for equal values in any process.

    Plain data: None, bools, numbers (floats by their exact bits), strings, bytes, numpy arrays
    (dtype, shape and bytes), tuples, lists, dicts, sets, enums and dataclass instances (their
    class and fields). Anything else raises :class:`Uncacheable`.

    >>> data_digest((1, 2.5, "a")) == data_digest((1, 2.5, "a"))
    True
    >>> data_digest(np.zeros(2)) == data_digest(np.zeros(2, np.float32))
    False
    >>> data_digest(print)
    Traceback (most recent call last):
    ...
    conformance.running.oracle_cache.Uncacheable: builtin_function_or_method is not plain data
    """
    digest = hashlib.sha256()
    _feed(digest, value)
    return digest.hexdigest()


def _feed(digest, value) -> None:
    if value is None or isinstance(value, (bool, int, str)):
        digest.update(f"{type(value).__name__}:{value!r};".encode())
    elif isinstance(value, float):
        digest.update(f"float:{value.hex()};".encode())
    elif isinstance(value, bytes):
        digest.update(b"bytes:%d;" % len(value) + value)
    elif isinstance(value, (np.ndarray, np.generic)):
        array = np.asarray(value)
        if array.dtype.hasobject:
            raise Uncacheable("an object array is not plain data")
        digest.update(f"array:{array.dtype.str}:{array.shape};".encode())
        digest.update(np.ascontiguousarray(array).tobytes())
    elif isinstance(value, enum.Enum):
        digest.update(f"enum:{type(value).__qualname__}.{value.name};".encode())
    elif isinstance(value, (tuple, list)):
        digest.update(f"{type(value).__name__}:{len(value)}(".encode())
        for item in value:
            _feed(digest, item)
        digest.update(b")")
    elif isinstance(value, dict):
        digest.update(f"dict:{len(value)}(".encode())
        for key_digest, item in sorted(((data_digest(k), v) for k, v in value.items()),
                                       key=lambda pair: pair[0]):
            digest.update(key_digest.encode())
            _feed(digest, item)
        digest.update(b")")
    elif isinstance(value, (set, frozenset)):
        digest.update(f"set:{len(value)}(".encode())
        for item_digest in sorted(data_digest(item) for item in value):
            digest.update(item_digest.encode())
        digest.update(b")")
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        kind = type(value)
        digest.update(f"dataclass:{kind.__module__}.{kind.__qualname__}(".encode())
        for field in dataclasses.fields(value):
            digest.update(field.name.encode() + b"=")
            _feed(digest, getattr(value, field.name))
        digest.update(b")")
    else:
        raise Uncacheable(f"{type(value).__name__} is not plain data")


def adapter_digest(module_name: str) -> str:
    """SHA-256 of the source of ``module_name`` and of every project module it imports, at any
    depth and inside functions too (lazy imports), with the packages that hold them. Read anew
    at each call (once per cached adapter): an edit of any of those files changes it.

    >>> adapter_digest("oracles.skimage2d") == adapter_digest("oracles.skimage2d")
    True
    """
    closure = _project_closure(module_name)
    if module_name not in closure:
        raise Uncacheable(f"the source of {module_name} is not a file to read")
    digest = hashlib.sha256()
    for name, path in sorted(closure.items()):
        digest.update(f"{name}:".encode() + hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def _module_file(name: str) -> Path | None:
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    return Path(spec.origin) if spec and spec.origin and spec.origin.endswith(".py") else None


def _project_closure(module_name: str) -> dict[str, Path]:
    """The modules that importing ``module_name`` runs from its own package and the
    project's: name -> source file (an adapter kept outside the project counts too)."""
    packages = {*_PROJECT_PACKAGES, module_name.split(".")[0]}
    found: dict[str, Path] = {}
    pending = [module_name]
    while pending:
        name = pending.pop()
        parts = name.split(".")
        for depth in range(1, len(parts) + 1):       # a module's packages run first
            prefix = ".".join(parts[:depth])
            if prefix in found or parts[0] not in packages:
                continue
            path = _module_file(prefix)
            if path is None:
                continue
            found[prefix] = path
            pending.extend(imported for imported in _imports(path, prefix,
                                                             path.name == "__init__.py")
                           if imported.split(".")[0] in packages)
    return found


def _imports(path: Path, module_name: str, is_package: bool) -> list[str]:
    """The absolute names of the modules ``path`` imports, wherever in the file."""
    package = module_name if is_package else module_name.rpartition(".")[0]
    names: list[str] = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.extend(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            names.append(base)
            names.extend(f"{base}.{alias.name}" for alias in node.names)   # submodules
    return names


@functools.lru_cache(maxsize=1)
def versions_digest() -> str:
    """SHA-256 of every installed distribution's name and version (what the lock installed).

    >>> len(versions_digest())
    64
    """
    from importlib.metadata import distributions
    names = sorted({f"{d.metadata['Name']}=={d.version}".lower() for d in distributions()})
    return hashlib.sha256("\n".join(names).encode()).hexdigest()


def platform_digest(libraries: tuple[Path, ...] | None = None) -> str:
    """SHA-256 of the machine, the C library, Python and the system libraries under the
    renderers (:data:`_PLATFORM_LIBRARIES`, in the multiarch library folders), each by real
    path, size and modification time: an upgraded Mesa or LLVM changes it.

    >>> platform_digest() == platform_digest()
    True
    """
    if libraries is None:
        libraries = _platform_libraries()
    described = [platform.machine(), platform.system(), platform.release(),
                 "-".join(platform.libc_ver()), sys.version]
    for library in sorted(set(libraries)):
        try:
            stat = library.stat()
        except OSError:
            continue
        described.append(f"{library}:{stat.st_size}:{stat.st_mtime_ns}")
    return hashlib.sha256("\n".join(described).encode()).hexdigest()


@functools.lru_cache(maxsize=1)
def _platform_libraries() -> tuple[Path, ...]:
    multiarch = sysconfig.get_config_var("MULTIARCH") or ""
    found: set[Path] = set()
    for folder in {Path(f"/usr/lib/{multiarch}"), Path(f"/lib/{multiarch}"), Path("/usr/lib64"),
                   Path("/usr/lib")}:
        if folder.is_dir():
            for pattern in _PLATFORM_LIBRARIES:
                found.update(path.resolve() for path in folder.glob(pattern))
    return tuple(found)


def cache_dir() -> Path | None:
    """The cache's folder: ``$CONFORMANCE_ORACLE_CACHE`` (``off`` for none), else
    :data:`DEFAULT_DIR`."""
    named = os.environ.get(ENVIRONMENT)
    if named is None:
        return DEFAULT_DIR
    return None if named.strip().lower() in ("", "off", "none", "0") else Path(named)


class OracleCache:
    """Entries on disk under ``folder``, each a checksum and a compressed pickle (see the
    module's docstring): :meth:`read` and :meth:`write` by a key's parts."""

    def __init__(self, folder: Path, max_bytes: int = MAX_BYTES):
        self.folder, self.max_bytes = Path(folder), max_bytes

    def _path(self, parts: dict[str, str]) -> Path:
        key = hashlib.sha256(repr(sorted(parts.items())).encode()).hexdigest()
        return self.folder / key[:2] / f"{key}.entry"

    def read(self, parts: dict[str, str]) -> dict | None:
        """The payload stored under ``parts``, or None (no entry, or one that fails its
        checksum, does not unpickle or holds other parts: removed)."""
        path = self._path(parts)
        try:
            blob = path.read_bytes()
        except OSError:
            return None
        payload = None
        if hashlib.sha256(blob[32:]).digest() == blob[:32]:
            try:
                payload = pickle.loads(zlib.decompress(blob[32:]))
            except Exception:       # a damaged entry of any kind is recomputed
                payload = None
        if not isinstance(payload, dict) or payload.get("parts") != parts:
            path.unlink(missing_ok=True)
            return None
        os.utime(path)              # recently used: kept by trim()
        return payload

    def write(self, parts: dict[str, str], payload: dict) -> bool:
        """Store ``payload`` (plain data and pickled answers) under ``parts``; False when the
        folder cannot be written."""
        data = zlib.compress(pickle.dumps({**payload, "parts": parts}, protocol=5), 1)
        path = self._path(parts)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
            with os.fdopen(handle, "wb") as out:
                out.write(hashlib.sha256(data).digest() + data)
            os.replace(temporary, path)
        except OSError:
            return False
        return True

    def trim(self) -> int:
        """Remove the least recently used entries until the folder holds at most
        ``max_bytes`` (and any temporary file a killed writer left); the bytes removed."""
        entries = []
        for path in self.folder.glob("*/*"):
            try:
                stat = path.stat()
            except OSError:
                continue
            entries.append((stat.st_mtime, stat.st_size, path))
        removed = 0
        total = sum(size for _, size, _ in entries)
        stale = time.time() - 3600         # a writer still at work renames its file within that
        for mtime, size, path in sorted(entries):
            if path.suffix == ".entry" and total - removed <= self.max_bytes:
                break
            if path.suffix == ".entry" or mtime < stale:
                path.unlink(missing_ok=True)
                removed += size
        return removed


class CachedOracle:
    """An oracle adapter whose answers come from an :class:`OracleCache` where they were
    computed before; attributes that are not methods are the adapter's own.

    A case's small answers (up to :data:`SMALL_BYTES` pickled: a 2D library's answer about one
    segment) are kept together, in one entry for the case (:meth:`begin` names it, :meth:`end`
    writes it), each still under its own call's key: ten thousand answers of a case are one
    file to read. A large answer (a render) has an entry of its own, found by any case that
    makes the same call. ``counts()`` says how many calls were answered from the cache (hits)
    and computed (misses) since the last :meth:`begin`.
    """

    def __init__(self, oracle, cache: OracleCache, version: str | None = None):
        self._oracle, self._cache = oracle, cache
        kind = type(oracle)
        if version is None:             # what the runner's workers pass: available()'s words
            version = str(oracle.available()[1])
        self._fixed = {"format": str(FORMAT),
                       "adapter": f"{kind.__module__}.{kind.__qualname__}:"
                                  f"{adapter_digest(kind.__module__)}",
                       "versions": hashlib.sha256(
                           f"{version}\n{versions_digest()}".encode()).hexdigest(),
                       "platform": platform_digest()}
        self._methods: dict[str, object] = {}
        # The seconds the last answer took to compute, read from its entry on a hit (the
        # renderer's own time, for the run's speed records), or None.
        self.last_seconds: float | None = None
        self.begin(None)

    def begin(self, group: str | None) -> None:
        """Start the calls of ``group`` (a case's key; None: no group, every answer in an
        entry of its own), reading the group's entry, and zero the counts."""
        self.hits = self.misses = 0
        self._group = None if group is None else {**self._fixed, "group": group}
        stored = self._cache.read(self._group) if self._group else None
        self._answers: dict[str, bytes] = stored["answers"] if stored else {}
        self._added = False

    def end(self) -> None:
        """Write the group's entry if a call of the group added an answer to it."""
        if self._group is not None and self._added:
            self._cache.write(self._group, {"answers": self._answers})
        self._added = False

    def counts(self) -> dict[str, int]:
        return {"hits": self.hits, "misses": self.misses}

    def __getattr__(self, name: str):
        if name in self._methods:
            return self._methods[name]
        value = getattr(self._oracle, name)
        if not callable(value) or isinstance(value, type) or name.startswith("_") or \
                name == "available":
            return value
        self._methods[name] = wrapped = self._cached(name, value)
        return wrapped

    def _lookup(self, call: str) -> dict | None:
        packed = self._answers.get(call)
        if packed is not None:
            return pickle.loads(packed)
        return self._cache.read({**self._fixed, "call": call})

    def _store(self, call: str, payload: dict) -> None:
        try:
            packed = pickle.dumps(payload, protocol=5)
        except Exception:           # a live object in the answer: not cached
            return
        if self._group is not None and len(packed) <= SMALL_BYTES:
            self._answers[call], self._added = packed, True
        else:
            self._cache.write({**self._fixed, "call": call}, payload)

    def _cached(self, name: str, method):
        @functools.wraps(method)
        def cached(*args, **kwargs):
            from oracles.base import NotSupported
            try:
                call = f"{name}:{data_digest((args, kwargs))}"
            except Uncacheable:
                return method(*args, **kwargs)
            entry = self._lookup(call)
            if entry is not None:
                self.hits += 1
                self.last_seconds = entry.get("seconds")
                if "refused" in entry:
                    raise NotSupported(entry["refused"])
                return entry["answer"]
            self.misses += 1
            started = time.perf_counter()
            try:
                answer = method(*args, **kwargs)
            except NotSupported as exc:
                self._store(call, {"refused": str(exc)})
                raise
            self.last_seconds = time.perf_counter() - started
            self._store(call, {"answer": answer, "seconds": self.last_seconds})
            return answer
        return cached


def cached(oracle, folder: Path | None):
    """``oracle`` behind the cache in ``folder``, or ``oracle`` itself where ``folder`` is None
    (the cache is off).

    >>> cached("an adapter", None)
    'an adapter'
    """
    return oracle if folder is None else CachedOracle(oracle, OracleCache(folder))
