"""`marcer rules ...` on a store in a temporary data directory, and `marcer rules check`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from marcer.cli import main
from marcer.rules import NoTrigger, Rule, RuleMonitor, RuleStore, TimeTrigger, ZoneTrigger
from marcer.rules.store import FILENAME

SRC = "def cheezit_up(self):\n    self.pick('cheezit')\n    self.place('top shelf')\n"


@pytest.fixture
def data_dir(tmp_path: Path) -> Path:
    with RuleStore(tmp_path / FILENAME) as store:
        m = RuleMonitor(store)
        m.add(Rule("cheezit_up", ZoneTrigger("zone 2", what="cheezit"), source=SRC,
                   utterance="when the cheezit is in zone 2 move it to the top shelf"))
        m.add(Rule("tidy", TimeTrigger(every_s=600), source="def tidy(self):\n    self.ready()\n"))
    return tmp_path


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, dict[str, Any]]:
    code = main(argv)
    out = capsys.readouterr().out.strip().splitlines()
    return code, json.loads(out[-1]) if out else {}


def test_check_json_and_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text("def r(self):\n    if self.check_condition():\n        import os\n")
    assert _json(capsys, ["rules", "check", str(bad), "--json"]) == (
        1, {"ok": False, "error": "UNSAFE_RULE", "line": 3, "reason": "import is not allowed",
            "function": "r"})
    good = tmp_path / "good.py"
    good.write_text(SRC)
    code, out = _json(capsys, ["rules", "check", str(good), "--json"])
    assert code == 0 and out["ok"] is True and out["error"] is None
    code, out = _json(capsys, ["rules", "check", str(tmp_path / "missing.py"), "--json"])
    assert code == 2 and out["ok"] is False
    assert main(["rules", "check", str(bad)]) == 1
    assert "bad.py:3: UNSAFE_RULE: import is not allowed" in capsys.readouterr().out


def test_list_show_enable_disable_move_remove(data_dir: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    base = ["rules", "--data-dir", str(data_dir)]
    code, out = _json(capsys, [*base, "list", "--json"])
    assert code == 0 and [r["name"] for r in out["rules"]] == ["cheezit_up", "tidy"]
    assert out["rules"][0]["trigger"]["class"] == "zone" and out["rules"][0]["source"] == SRC
    code, out = _json(capsys, [*base, "show", "tidy", "--json"])
    assert code == 0 and out["rule"]["trigger"]["every_s"] == 600
    assert [e["kind"] for e in out["events"]] == ["added"]
    assert main([*base, "disable", "tidy"]) == 0
    assert main([*base, "move", "tidy", "0"]) == 0
    code, out = _json(capsys, [*base, "list", "--json"])
    assert [(r["name"], r["enabled"]) for r in out["rules"]] == [("tidy", False),
                                                                ("cheezit_up", True)]
    assert main([*base, "enable", "tidy"]) == 0
    assert main([*base, "remove", "cheezit_up"]) == 0
    assert main([*base, "show", "cheezit_up"]) == 2
    capsys.readouterr()
    assert main([*base, "list"]) == 0
    assert "tidy" in capsys.readouterr().out


def test_export_then_import_round_trip(data_dir: Path, tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    base = ["rules", "--data-dir", str(data_dir)]
    out_file = tmp_path / "rules.yaml"
    assert main([*base, "export", str(out_file)]) == 0
    exported = yaml.safe_load(out_file.read_text())
    assert [r["name"] for r in exported["rules"]] == ["cheezit_up", "tidy"]
    assert exported["rules"][0]["source"] == SRC
    other = tmp_path / "other"
    assert main(["rules", "--data-dir", str(other), "import", str(out_file)]) == 0
    assert main(["rules", "--data-dir", str(other), "import", str(out_file)]) == 2  # exists
    assert main(["rules", "--data-dir", str(other), "import", str(out_file), "--replace"]) == 0
    with RuleStore(other / FILENAME) as store:
        rules = RuleMonitor(store).rules()
    assert [(r.name, r.source, r.trigger) for r in rules] == [
        ("cheezit_up", SRC, ZoneTrigger("zone 2", what="cheezit")),
        ("tidy", "def tidy(self):\n    self.ready()\n", TimeTrigger(every_s=600))]
    capsys.readouterr()


def test_import_refuses_unsafe_programs(tmp_path: Path) -> None:
    rules = {"rules": [Rule("ok", NoTrigger(), source="def ok(self):\n    self.wave()\n")
                       .to_json(),
                       {"name": "evil", "trigger": {"class": "none"},
                        "source": "def evil(self):\n    open('/tmp/x', 'w')\n"}]}
    f = tmp_path / "in.yaml"
    f.write_text(yaml.safe_dump(rules))
    assert main(["rules", "--data-dir", str(tmp_path), "import", str(f)]) == 1
    with RuleStore(tmp_path / FILENAME) as store:
        assert RuleMonitor(store).rules() == []  # nothing imported
    f.write_text("rules: [{name: x}]")
    assert main(["rules", "--data-dir", str(tmp_path), "import", str(f)]) == 2
