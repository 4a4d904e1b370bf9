"""`marcer bench speech --set replay=REPORT`: a `--report` run's choices made again with other
thresholds, without synthesising or hearing the stream again (seconds, not half an hour).

The recogniser's n-best lists, scores and wake scores are the report's, so only what comes
after recognition can change: which hypothesis is chosen, whether to ask first, whether a weak
wake is ignored, and (raising `wake_score`) which utterances wake at all. A lower `wake_score`
cannot be replayed: what did not wake then was never recognised, so it stays missed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from marcer.bench.registry import BenchSettingError, Metric
from marcer.language.corpus import Entry
from marcer.language.interpreter import Interpreter
from marcer.language.rulegen import draft_rule
from marcer.speech.pipeline import Heard, Listener

if TYPE_CHECKING:
    from marcer.bench.speech import Scenes


def read_report(path: str) -> dict[str, Any]:
    """A speech benchmark report, or BenchSettingError naming what is wrong with it."""
    try:
        report = json.loads(Path(path).read_text())
    except OSError as exc:
        raise BenchSettingError(f"--set replay={path}: cannot read it ({exc.strerror})") \
            from None
    except json.JSONDecodeError as exc:
        raise BenchSettingError(f"--set replay={path}: not JSON (line {exc.lineno})") from None
    conditions = report.get("conditions") if isinstance(report, dict) else None
    if not conditions or any("chatter_s" not in c for c in conditions.values()):
        raise BenchSettingError(f"--set replay={path}: not a speech report of this version "
                                "(write one with `marcer bench speech --report FILE`)")
    return report


def _below(row: dict[str, Any], floor: float) -> bool:
    """Whether the row's wake phrase scored under the wake floor (unscored: never)."""
    return row["wake_score"] is not None and float(row["wake_score"]) < floor


def _heard(row: dict[str, Any]) -> Heard:
    return Heard(woke=True, n_best=list(row["n_best"]),
                 scores=[math.nan if s is None else float(s) for s in row["scores"]],
                 wake_score=math.nan if row["wake_score"] is None else float(row["wake_score"]))


def replay(report: dict[str, Any], listener: Listener, entries: dict[tuple[str, str], Entry],
           scenes: Scenes, exact: Callable[[str, str, Entry], bool],
           params: dict[str, object]) -> list[Metric]:
    """Each condition's commands and woken chatter decided again by the listener's
    thresholds; `exact(text, said, entry)` says whether a text gives the entry's intent."""
    floor = listener.confidence.wake
    rows: list[Metric] = []
    for condition, found in report["conditions"].items():
        commands, woke, right, asked = 0, 0, 0, 0
        for row in found["commands"]:
            commands += 1
            woke += row.get("miss") == "bare"  # the wake word alone: woken, nothing heard
            if "n_best" not in row or _below(row, floor):
                continue  # did not wake then, or would not now
            entry = entries.get((row["scene"], row["said"]))
            if entry is None:
                raise BenchSettingError(f"--set replay: {row['said']!r} is in no corpus the "
                                        "report's settings name")
            woke += 1
            heard = listener.decide(_heard(row), scenes.interpreter(entry))
            right += heard.chosen is not None and exact(heard.chosen, row["said"], entry)
            asked += heard.unsure
        answered = 0
        for row in found["chatter_woke"]:
            if row["bare"] or _below(row, floor):
                continue
            heard = listener.decide(_heard(row), Interpreter(scenes.graph(row["scene"]),
                                                             rule_parser=draft_rule))
            answered += not heard.ignored
        minutes = found["chatter_s"] / 60.0
        at = {**params, "noise": condition, "replay": True}
        rows += [
            Metric("exact_intent_rate", round(right / max(commands, 1), 4), "ratio",
                   {**at, "voice": "all", "commands": commands}),
            Metric("asked_rate", round(asked / max(commands, 1), 4), "ratio", at),
            Metric("wake_detection_rate", round(woke / max(commands, 1), 4), "ratio", at),
            Metric("false_wakes_per_minute", round(answered / max(minutes, 1e-9), 3), "1/min",
                   {**at, "minutes_of_other_speech": round(minutes, 2)}),
        ]
    return rows
