"""Write outputs so that a failure or a kill never leaves a half-written file or folder behind.

* :func:`write_atomically` writes one file through a temporary file in the target folder, then
  renames it into place (the rename is atomic).
* :func:`staging_folder` and :func:`publish_folder` build a whole output folder beside the target and
  swap it in. An existing target is merged (items the new result does not have are kept) without ever
  being modified in place: the merged folder is assembled in the staging folder (the kept items as
  hard links) and exchanged with the target in one ``renameat2(RENAME_EXCHANGE)`` call where Linux
  offers it, so that after a kill at any moment the target is either the old or the new result. Where
  the exchange is not available, the target is renamed to a backup and the staging folder renamed in;
  a kill between the two renames leaves the backup, which the next run restores.
* Staging folders and backups of runs that were killed are cleaned up by the next run (a pid in their
  name tells whether their run is still alive).
* :func:`check_output` refuses a bad target (a file where a folder is needed, an unwritable folder)
  before any work is done.
"""
from __future__ import annotations

import ctypes
import errno
import os
import shutil
import tempfile
import time
from pathlib import Path

from symfold.errors import OutputError

STAGE_PREFIX = ".symfold-stage-"
BACKUP_PREFIX = ".symfold-old-"
LEGACY_PREFIX = ".symfold-fold-"  # staging folders of earlier versions (no pid in the name)
LEGACY_AGE_S = 3600.0
#: bytes a staging or backup folder's name adds to its target's: the prefix, ".<pid>." and mkdtemp's 8 characters
STAGING_NAME_EXTRA = 48


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _describe(error: OSError) -> str:
    reason = {errno.ENOSPC: "the disk is full", errno.EROFS: "the file system is read-only",
              errno.EACCES: "permission denied", errno.EPERM: "permission denied",
              errno.ENOTDIR: "a part of the path is a file, not a folder", errno.EDQUOT: "the disk quota is exceeded"}
    return reason.get(error.errno, error.strerror or str(error))


def _nearest_existing(path: Path) -> Path:
    path = Path(os.path.abspath(path))
    while not path.exists() and path.parent != path:
        path = path.parent
    return path


#: pseudo file systems whose "files" are the kernel's (writing there is never an output); /dev/shm is a
#: real temporary file system
_VIRTUAL_ROOTS = ("/proc", "/sys", "/dev")
_VIRTUAL_EXCEPTIONS = ("/dev/shm",)


def _limits(path: Path) -> tuple[int, int]:
    """(longest name, longest path) in bytes where ``path`` would be created."""
    try:
        where = _nearest_existing(path)
        return os.pathconf(where, "PC_NAME_MAX"), os.pathconf(where, "PC_PATH_MAX")
    except (OSError, ValueError):
        return 255, 4096


def check_output(path, field: str, folder: bool = False) -> Path:
    """Refuse an output target that cannot be written, before any work: an empty name, a name or path longer
    than the file system allows, a dangling symlink, a device or other non-regular file, a place in /proc,
    /sys or /dev, a folder where a file is wanted (or a file where a folder is), a parent that is a file, an
    unwritable or read-only location."""
    if str(path).strip() == "":
        raise OutputError(field, "must name a file or folder, got an empty string")
    path = Path(path)
    name_max, path_max = _limits(path)
    absolute = os.path.abspath(path)
    if len(os.fsencode(absolute)) >= path_max:
        raise OutputError(field, f"the path is {len(os.fsencode(absolute))} bytes long, the file system allows "
                                 f"fewer than {path_max}")
    long = next((part for part in path.parts if len(os.fsencode(part)) > name_max), None)
    if long is not None:
        raise OutputError(field, f"a name of {len(os.fsencode(long))} bytes ({long[:20]}...), the file system "
                                 f"allows {name_max}")
    room = name_max - STAGING_NAME_EXTRA  # a folder is built beside itself under a longer name
    if folder and len(os.fsencode(path.name)) > room:
        raise OutputError(field, f"a folder name of {len(os.fsencode(path.name))} bytes ({path.name[:20]}...); at "
                                 f"most {room} (its staging folder beside it needs {STAGING_NAME_EXTRA} more)")
    real = os.path.realpath(absolute)
    for root in _VIRTUAL_ROOTS:
        if (real == root or real.startswith(root + "/")) and not any(
                real == keep or real.startswith(keep + "/") for keep in _VIRTUAL_EXCEPTIONS):
            raise OutputError(field, f"{path} is in {root}, the kernel's pseudo file system, not a place for output")
    if path.is_symlink() and not path.exists():
        raise OutputError(field, f"{path} is a symbolic link to nothing ({os.readlink(path)})")
    if folder and path.exists() and not path.is_dir():
        raise OutputError(field, f"{path} exists and is not a folder")
    if not folder and path.is_dir():
        raise OutputError(field, f"{path} is a folder; give a file name")
    if not folder and path.exists() and not path.is_file():
        raise OutputError(field, f"{path} exists and is not a regular file (a device or a pipe)")
    existing = _nearest_existing(path if path.is_dir() else path.parent)  # an existing file is overwritten
    if not existing.is_dir():
        raise OutputError(field, f"{existing} is a file, so {path} cannot be created")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputError(field, f"{existing} is not writable")
    return path


def write_atomically(path, writer, field: str = "output") -> Path:
    """Call ``writer(temporary_path)`` in the target folder, then move the file into place."""
    path = Path(path)
    check_output(path, field)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(suffix=path.suffix, prefix=".symfold-", dir=path.parent)
        os.close(fd)
        writer(Path(tmp))
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it private; the result is an ordinary file
        os.replace(tmp, path)
        tmp = None
    except OSError as error:
        raise OutputError(field, f"cannot write {path}: {_describe(error)}") from None
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
    return path


# ------------------------------------------------------------------------------------------ folders
def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _owner_pid(name: str) -> int | None:
    """The pid in a staging or backup name ``<prefix><target>.<pid>.<random>``."""
    parts = name.rsplit(".", 2)
    try:
        return int(parts[-2])
    except (IndexError, ValueError):
        return None


def clean_stale(parent, target_name: str | None = None) -> list[str]:
    """Remove staging folders of dead runs in ``parent``; restore (or drop) their backups. Returns what it did."""
    parent = Path(parent)
    done = []
    if not parent.is_dir():
        return done
    for entry in sorted(parent.iterdir()):
        if entry.name.startswith(LEGACY_PREFIX) and time.time() - entry.stat().st_mtime > LEGACY_AGE_S:
            shutil.rmtree(entry, ignore_errors=True)
            done.append(f"removed {entry.name}")
            continue
        for prefix in (STAGE_PREFIX, BACKUP_PREFIX):
            if not entry.name.startswith(prefix):
                continue
            rest = entry.name[len(prefix):]
            target = rest.rsplit(".", 2)[0]
            if target_name is not None and target != target_name:
                continue
            pid = _owner_pid(entry.name)
            if pid is not None and pid != os.getpid() and _alive(pid):
                continue
            if prefix == BACKUP_PREFIX and not (parent / target).exists():
                os.replace(entry, parent / target)  # a run died between its two renames: the old result back
                done.append(f"restored {target} from {entry.name}")
            else:
                shutil.rmtree(entry, ignore_errors=True)
                done.append(f"removed {entry.name}")
    return done


def staging_folder(target, field: str = "--out") -> Path:
    """A fresh, empty folder beside ``target`` to build it in (stale ones of dead runs are removed first)."""
    target = check_output(target, field, folder=True)
    parent = target.parent if str(target.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        clean_stale(parent, target.name)
        staging = Path(tempfile.mkdtemp(prefix=f"{STAGE_PREFIX}{target.name}.{os.getpid()}.", dir=parent))
        staging.chmod(0o777 & ~_umask())  # mkdtemp makes it private; the result is an ordinary folder
    except OSError as error:
        raise OutputError(field, f"cannot create a folder beside {target}: {_describe(error)}") from None
    return staging


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Swap two existing paths atomically (Linux renameat2 RENAME_EXCHANGE); False where unavailable."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    code = ctypes.get_errno()
    unsupported = {errno.ENOSYS, errno.EINVAL}
    unsupported |= {getattr(errno, name) for name in ("ENOTSUP", "EOPNOTSUPP") if hasattr(errno, name)}
    if code in unsupported:
        return False
    raise OSError(code, os.strerror(code))


def _link_tree(source: Path, destination: Path) -> None:
    """Hard-link (or copy, where links are refused) the item ``source`` to ``destination``."""
    def link(src, dst):
        try:
            os.link(src, dst)
        except OSError:
            shutil.copy2(src, dst)

    if source.is_dir() and not source.is_symlink():
        shutil.copytree(source, destination, symlinks=True, copy_function=link)
    elif source.is_symlink():
        os.symlink(os.readlink(source), destination)
    else:
        link(source, destination)


def publish_folder(staging, target, field: str = "--out") -> None:
    """Put the finished ``staging`` folder in the place of ``target``, merged with what ``target`` already
    holds (same-named items replaced), so that ``target`` is always either the old or the new result."""
    staging, target = Path(staging), Path(target)
    try:
        if not target.exists():
            os.replace(staging, target)  # atomic: the target appears complete
            return
        for item in target.iterdir():  # keep what the new result does not replace, without touching it
            if item.name.startswith(".symfold-"):
                continue  # a temporary file of a killed run (write_atomically's): not part of any result
            if not (staging / item.name).exists() and not (staging / item.name).is_symlink():
                _link_tree(item, staging / item.name)
        if _exchange(staging, target):
            shutil.rmtree(staging, ignore_errors=True)  # now the old result
            return
        backup = Path(tempfile.mkdtemp(prefix=f"{BACKUP_PREFIX}{target.name}.{os.getpid()}.", dir=target.parent))
        backup.rmdir()
        os.replace(target, backup)
        os.replace(staging, target)
        shutil.rmtree(backup, ignore_errors=True)
    except OSError as error:
        raise OutputError(field, f"cannot write {target}: {_describe(error)}") from None
