"""What the script tests share (tests/test_*.py run by ctest with the chuteflow binary as their
first argument): the repository's root, a fresh folder per test, and a command that must
succeed."""
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent


class ScriptCase(unittest.TestCase):
    binary = None  # the chuteflow binary, set by main()

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def run_ok(self, *cmd):
        """Runs cmd from the repository's root; fails the test unless it exits 0."""
        r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, cwd=SOURCE)
        self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        return r.stdout + r.stderr


def main():
    ScriptCase.binary = str(Path(sys.argv.pop(1)).resolve())
    unittest.main()
