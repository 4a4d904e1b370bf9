"""An interrupted write leaves the old file whole: the zones file and `marcer rules export`.

The interruption is real: the writing process runs under a file-size limit (RLIMIT_FSIZE,
which binds root too), so the kernel cuts the new file's write short part way through.
"""

from __future__ import annotations

import resource
import signal
import subprocess
import sys
from pathlib import Path

from marcer.rules.model import Rule
from marcer.rules.monitor import RuleMonitor
from marcer.rules.store import FILENAME, RuleStore
from marcer.ui.zone_store import SavedZone, ZoneStore

LIMIT_B = 64 * 1024
"""Files the limited process writes may not grow past this."""


def _limited() -> None:
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a failed write, not a killed process
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT_B, LIMIT_B))


def _run_limited(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True,
                          timeout=60, preexec_fn=_limited)


def test_an_interrupted_export_leaves_the_old_file(tmp_path: Path) -> None:
    with RuleStore(tmp_path / FILENAME) as store:
        monitor = RuleMonitor(store)
        monitor.add(Rule.from_json({"name": "first", "trigger": {"class": "time", "after_s": 60},
                                    "actions": [["wave"]]}))
        out = tmp_path / "rules.yaml"
        old = subprocess.run([sys.executable, "-m", "marcer.cli", "rules", "--data-dir",
                              str(tmp_path), "export", str(out)], check=True, timeout=60)
        assert old.returncode == 0
        before = out.read_bytes()
        # Enough rules that the next export is larger than the limit.
        store.write(rules=[Rule.from_json({"name": f"r{i}", "order": i + 1, "utterance": "x" * 400,
                                           "trigger": {"class": "time", "after_s": 60},
                                           "actions": [["wave"]]}) for i in range(300)])
    cut = _run_limited("-m", "marcer.cli", "rules", "--data-dir", str(tmp_path), "export",
                       str(out))
    assert cut.returncode == 2 and "cannot write" in cut.stderr, cut.stderr
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")) == []


def test_an_interrupted_zone_save_leaves_the_old_file(tmp_path: Path) -> None:
    path = tmp_path / "zones.json"
    ZoneStore(path).save("blocks", [SavedZone("zone 1", (0.5, 0.0), (0.1, 0.1, 0.02))])
    before = path.read_bytes()
    script = ("from marcer.ui.zone_store import SavedZone, ZoneStore\n"
              "zones = [SavedZone(f'zone {i}', (0.5, 0.0), (0.1, 0.1, 0.02))\n"
              "         for i in range(2000)]\n"
              f"ZoneStore({str(path)!r}).save('blocks', zones)\n")
    cut = _run_limited("-c", script)
    assert cut.returncode != 0 and "File too large" in cut.stderr, cut.stderr
    assert path.read_bytes() == before
    assert ZoneStore(path).load("blocks") == [SavedZone("zone 1", (0.5, 0.0), (0.1, 0.1, 0.02))]
    assert [p.name for p in tmp_path.iterdir()] == ["zones.json"]
