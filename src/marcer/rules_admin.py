"""Rule administration by voice or text: by number ("rule 2") or by words ("the shelf rule")."""

from __future__ import annotations

from marcer.errors import ErrorCode
from marcer.language.intents import RuleAdminIntent
from marcer.language.lexicon import number
from marcer.rules.book import RuleBook


def find_rule(monitor: RuleBook, ref: str | None) -> str | None:
    """The rule a number (1 = first) or some words of its name or description refer to."""
    rules = monitor.rules()
    if not ref or not rules:
        return None
    n = number(ref)
    if n is not None and n == int(n) and 1 <= n <= len(rules):
        return rules[int(n) - 1].name
    words = [w for w in ref.lower().replace("_", " ").split() if w not in ("the", "my", "a")]
    hits = [r.name for r in rules
            if all(w in f"{r.name.replace('_', ' ')} {r.describe().lower()}" for w in words)]
    return hits[0] if len(hits) == 1 else None


def list_rules(monitor: RuleBook) -> str:
    """Every rule, numbered, with its description and whether it is on."""
    rules = monitor.rules()
    if not rules:
        return "You have no rules."
    lines = [f"Rule {i}: {r.describe()}" + ("" if r.enabled else " (disabled)")
             for i, r in enumerate(rules, 1)]
    return f"You have {len(rules)} rule{'s' if len(rules) != 1 else ''}. " + " ".join(lines)


def _administer_all(monitor: RuleBook, op: str) -> str:
    """ "Remove every rule", "switch all my rules off"."""
    rules = monitor.rules()
    if not rules:
        return "You have no rules."
    for r in rules:
        if op == "enable":
            monitor.enable(r.name)
        elif op == "disable":
            monitor.disable(r.name, "by request")
        else:
            monitor.remove(r.name)
    done = {"enable": "are on", "disable": "are off", "remove": "are removed"}[op]
    return f"All {len(rules)} rule{'s' if len(rules) != 1 else ''} {done}."


def administer(monitor: RuleBook, intent: RuleAdminIntent) -> tuple[str, ErrorCode | None]:
    """Carry out a rule-admin intent; the reply, and an error code if it could not be done."""
    if intent.op == "list":
        return list_rules(monitor), None
    if intent.rule == "all" and intent.op in ("enable", "disable", "remove"):
        return _administer_all(monitor, intent.op), None
    name = find_rule(monitor, intent.rule)
    if name is None:
        return (f"I do not know which rule you mean by {intent.rule!r}. Say 'list my rules' "
                "to hear their numbers.", ErrorCode.NOT_UNDERSTOOD)
    if intent.op == "enable":
        monitor.enable(name)
        return f"Rule {name} is on.", None
    if intent.op == "disable":
        monitor.disable(name, "by request")
        return f"Rule {name} is off.", None
    if intent.op == "remove":
        monitor.remove(name)
        return f"I removed rule {name}.", None
    if intent.op == "rename" and intent.value:
        new = "_".join(intent.value.split())
        monitor.rename(name, new)
        return f"Rule {name} is now called {new}.", None
    if intent.op == "move" and intent.value:
        last = len(monitor.rules()) - 1
        pos = {"top": 0, "first": 0, "front": 0, "bottom": last, "last": last, "end": last}.get(
            intent.value)
        if pos is None:
            n = number(intent.value)
            if n is None:
                return f"I cannot move a rule to {intent.value!r}.", ErrorCode.NOT_UNDERSTOOD
            pos = int(n) - 1
        monitor.reorder(name, pos)
        return f"Rule {name} is now number {monitor.rules().index(monitor.get(name)) + 1}.", None
    return "I did not understand what to do with the rule.", ErrorCode.NOT_UNDERSTOOD
