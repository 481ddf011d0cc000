#!/usr/bin/python3
"""atomic_file (tools/scenario), the scenario tools' one atomic write: the file and its
folder are fsynced, and a failure at any step leaves the old file and no temporary file.

usage: test_atomic_file.py TOOLS_SCENARIO_DIR
"""
import os
import sys
import tempfile
import unittest
from unittest import mock

sys.path.insert(0, sys.argv.pop(1))
sys.dont_write_bytecode = True  # nothing beside the tools in the source tree
import atomic_file  # noqa: E402


class AtomicFile(unittest.TestCase):
    def setUp(self):
        self.tmpdir = tempfile.TemporaryDirectory()
        self.d = self.tmpdir.name
        self.path = os.path.join(self.d, "summary.json")

    def tearDown(self):
        self.tmpdir.cleanup()

    def read(self):
        with open(self.path, encoding="utf-8") as f:
            return f.read()

    def test_writes_and_syncs_the_file_and_its_folder(self):
        real = os.fsync
        with mock.patch.object(atomic_file.os, "fsync", side_effect=real) as fs:
            atomic_file.write_text(self.path, "first\n")
        self.assertEqual(fs.call_count, 2)  # the file before the rename, the folder after
        atomic_file.write_text(self.path, "second ü\n")
        self.assertEqual(self.read(), "second ü\n")
        self.assertEqual(os.listdir(self.d), ["summary.json"])

    def test_a_failed_fsync_leaves_the_old_file_and_no_temporary(self):
        atomic_file.write_text(self.path, "good\n")
        with mock.patch.object(atomic_file.os, "fsync", side_effect=OSError(5, "EIO")):
            with self.assertRaises(OSError):
                atomic_file.write_text(self.path, "never seen\n")
        self.assertEqual(self.read(), "good\n")
        self.assertEqual(os.listdir(self.d), ["summary.json"])

    def test_commit_puts_a_closed_file_in_place_and_a_missing_one_raises(self):
        atomic_file.write_text(self.path, "old\n")
        tmp = os.path.join(self.d, ".fig.tmp.png")
        with open(tmp, "w") as f:
            f.write("new\n")
        atomic_file.commit(tmp, self.path)
        self.assertEqual(self.read(), "new\n")
        with self.assertRaises(OSError):
            atomic_file.commit(tmp, self.path)
        self.assertEqual(self.read(), "new\n")
        self.assertEqual(os.listdir(self.d), ["summary.json"])

    def test_a_missing_folder_raises_and_writes_nothing(self):
        with self.assertRaises(OSError):
            atomic_file.write_text(os.path.join(self.d, "no", "x.json"), "x")
        self.assertEqual(os.listdir(self.d), [])


if __name__ == "__main__":
    unittest.main()
