"""The rules panel: every rule with its description and trigger, its Python source on demand,
and enable / disable, move up, move down and delete; below them, what a rule program can ask
the robot to do (read from the action specs).

Each button says the matching sentence ("disable rule 2") through System.say on the loop's
thread, so the browser and the voice share one validated path.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser

from marcer.actions import specs
from marcer.rules.model import Rule
from marcer.system import System
from marcer.ui.panels import Call

Signature = tuple[tuple[str, bool], ...]


class RulesPanel:
    """Lists the Rule Monitor's rules, rebuilt when rules are added, removed, moved or toggled."""

    def __init__(self, server: viser.ViserServer, system: System, call: Call,
                 log: list[str]):
        self.server, self.system, self.call, self.log = server, system, call, log
        self.folder = server.gui.add_folder("Rules", order=20)
        with self.folder:
            self.summary = server.gui.add_markdown("*No rules yet.*")
            # Below every rule's folder (those take orders from 100 up).
            with server.gui.add_folder("What a rule can do", order=1e9,
                                       expand_by_default=False):
                self.api = server.gui.add_markdown(rule_actions_markdown())
        self._handles: list[Any] = []
        self._details: dict[str, viser.GuiMarkdownHandle] = {}
        self._shown: dict[str, str] = {}
        self._signature: Signature | None = None

    def admin(self, verb: str, name: str, suffix: str = "") -> None:
        """Say "<verb> rule <its number><suffix>" for a rule, on the loop's thread."""
        def run() -> None:
            names = [r.name for r in self.system.rules.rules()]
            if name in names:
                text = f"{verb} rule {names.index(name) + 1}{suffix}"
                self.log.append(f"**You:** {text}")
                self.system.say(text)

        self.call(run)

    def sync(self) -> None:
        """Rebuild the list if its structure changed; refresh fire counts."""
        rules = self.system.rules.rules()
        signature = tuple((r.name, r.enabled) for r in rules)
        if signature != self._signature:
            self._signature = signature
            self._rebuild(rules)
        for rule in rules:
            handle = self._details.get(rule.name)
            text = _details(rule)
            if handle is not None and self._shown.get(rule.name) != text:
                handle.content = text
                self._shown[rule.name] = text

    def _rebuild(self, rules: list[Rule]) -> None:
        for handle in self._handles:
            handle.remove()
        self._handles, self._details, self._shown = [], {}, {}
        on = sum(r.enabled for r in rules)
        self.summary.content = (f"{len(rules)} rule(s), {on} on." if rules
                                else "*No rules yet.*")
        gui = self.server.gui
        with self.folder:
            for i, rule in enumerate(rules):
                folder = gui.add_folder(f"{i + 1}. {rule.name}", order=100 + i)
                self._handles.append(folder)
                with folder:
                    self._details[rule.name] = gui.add_markdown(_details(rule))
                    source = gui.add_markdown(f"```python\n{rule.source or '(actions only)'}\n```",
                                              visible=False)
                    toggle = gui.add_button("Disable" if rule.enabled else "Enable")
                    show = gui.add_button("Show source")
                    up = gui.add_button("Move up", disabled=i == 0)
                    down = gui.add_button("Move down", disabled=i == len(rules) - 1)
                    delete = gui.add_button("Delete", color="red")
                self._wire(rule, toggle, show, (up, down), delete, source)

    def _wire(self, rule: Rule, toggle: viser.GuiButtonHandle, show: viser.GuiButtonHandle,
              moves: tuple[viser.GuiButtonHandle, viser.GuiButtonHandle],
              delete: viser.GuiButtonHandle, source: viser.GuiMarkdownHandle) -> None:
        name, enabled = rule.name, rule.enabled

        def on(handler: Callable[[], None]) -> Callable[[viser.GuiEvent], None]:
            return lambda _event: handler()

        toggle.on_click(on(lambda: self.admin("disable" if enabled else "enable", name)))
        moves[0].on_click(on(lambda: self.move(name, -1)))
        moves[1].on_click(on(lambda: self.move(name, +1)))
        delete.on_click(on(lambda: self.admin("delete", name)))

        def flip() -> None:
            source.visible = not source.visible
            show.label = "Hide source" if source.visible else "Show source"

        show.on_click(on(flip))

    def move(self, name: str, step: int) -> None:
        """Say "move rule <n> to <n + step>" (step -1 is up), on the loop's thread; a move past
        either end of the list says nothing."""
        def run() -> None:
            names = [r.name for r in self.system.rules.rules()]
            if name in names and 0 <= names.index(name) + step < len(names):
                i = names.index(name) + 1
                text = f"move rule {i} to {i + step}"
                self.log.append(f"**You:** {text}")
                self.system.say(text)

        self.call(run)


def rule_actions_markdown() -> str:
    """One line per action a rule program may call: its call, summary and hand precondition."""
    lines = []
    for spec in specs():
        if spec.rule_call:
            needs = f" (needs {spec.precondition.needs})" if spec.precondition else ""
            lines.append(f"- `self.{spec.signature}`: {spec.summary}{needs}")
    return "\n".join(lines)


def _details(rule: Rule) -> str:
    state = "on" if rule.enabled else "**off**"
    fired = f", fired {rule.fire_count} time(s)" if rule.fire_count else ""
    return (f"{rule.description or rule.utterance}\n\n*Trigger:* {rule.trigger.describe()} "
            f"({state}{fired})")
