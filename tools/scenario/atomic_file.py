#!/usr/bin/python3
"""Atomic file replacement for the scenario tools, the steps of cosmos::write_file_atomic
(gaitlib/writer/atomic_write.hpp): a temporary file in the target's folder, fsync, rename,
fsync of the folder. On a failure the temporary file is removed and the target is left as
it was, so a failed run never replaces a good file.

usage: a library: import atomic_file; atomic_file.write_text(PATH, TEXT) writes TEXT,
atomic_file.commit(TMP, PATH) puts a complete, closed file TMP (in PATH's folder) in place.
Run as a program it prints this.
"""
import os
import sys


def _remove(tmp):
    try:
        os.unlink(tmp)
    except OSError:
        pass


def commit(tmp, path):
    """Makes the closed file tmp path's new content: fsync, rename, fsync of the folder.
    Raises OSError (tmp removed, path untouched if the rename did not happen)."""
    try:
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        _remove(tmp)
        raise
    # The rename itself is durable only once the folder is synced.
    fd = os.open(os.path.dirname(os.path.abspath(path)), os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_text(path, text):
    """text (UTF-8) to path atomically; the pid in the temporary name keeps two writers apart."""
    tmp = "%s.tmp%d" % (path, os.getpid())
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
    except BaseException:
        _remove(tmp)
        raise
    commit(tmp, path)


if __name__ == "__main__":
    print(__doc__)
    sys.exit(0 if sys.argv[1:] in ([], ["-h"], ["--help"]) else 2)
