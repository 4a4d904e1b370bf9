"""Stage (c) of rule generation: one sentence the person approves.

"When the cheezit is in zone 1, I will move it to the top shelf."
"""

from __future__ import annotations

from marcer.actions import Action
from marcer.rules.model import NoTrigger, TimeTrigger, Trigger, ZoneTimeTrigger, ZoneTrigger

_DAY_NAMES = ("Monday", "Tuesday", "Wednesday", "Thursday", "Friday", "Saturday", "Sunday")


def duration(seconds: float) -> str:
    """ "15 seconds", "5 minutes", "1 hour", "90 seconds"."""
    for unit, size in (("hour", 3600), ("minute", 60)):
        if seconds >= size and seconds % size == 0:
            count = int(seconds // size)
            return f"{count} {unit}" + ("s" if count != 1 else "")
    secs = round(seconds, 1)
    return f"{secs:g} second" + ("s" if secs != 1 else "")


def _clock(at: str) -> str:
    hour, minute = (int(x) for x in at.split(":")[:2])
    suffix = "am" if hour < 12 else "pm"
    h12 = hour % 12 or 12
    return f"{h12}:{minute:02d} {suffix}" if minute else f"{h12} {suffix}"


def describe_trigger(trigger: Trigger, subject: str | None, on_surface: bool = False) -> str:
    """The trigger's words at the start of the sentence."""
    if isinstance(trigger, NoTrigger):
        return "Right now"
    if isinstance(trigger, TimeTrigger):
        if trigger.after_s is not None:
            return f"In {duration(trigger.after_s)}"
        if trigger.every_s is not None:
            return f"Every {duration(trigger.every_s)}"
        days = ("day" if not trigger.weekdays else
                "weekday" if trigger.weekdays == (0, 1, 2, 3, 4) else
                " and ".join(_DAY_NAMES[d] for d in trigger.weekdays))
        return f"Every {days} at {_clock(trigger.at or '00:00')}"
    who = f"the {subject}" if subject else (f"a {trigger.category}" if trigger.category
                                            else "something")
    prep = "on" if on_surface else "in"
    if isinstance(trigger, ZoneTimeTrigger):
        return (f"When {who} has been {prep} {_the(trigger.where)} for "
                f"{duration(trigger.seconds)}")
    assert isinstance(trigger, ZoneTrigger)
    return f"When {who} is {prep} {_the(trigger.where)}"


def _the(place: str) -> str:
    return place if place.startswith("zone") else f"the {place}"


def describe_actions(actions: tuple[Action, ...], subject: str | None,
                     them: str | None = None) -> str:
    """What the robot will do, as "I will ..." words; `them` names what "it" loops over."""
    parts: list[str] = []
    i = 0
    while i < len(actions):
        a = actions[i]
        nxt = actions[i + 1] if i + 1 < len(actions) else None
        words = (them or "it") if a.target in ("it", subject) else _the(a.target or "")
        if a.op == "pick" and nxt is not None and nxt.op == "place":
            parts.append(f"move {words} to {_the(nxt.target or '')}")
            i += 2
            continue
        parts.append(a.spec.phrase.format(t=words if a.goal is None else str(a.goal)))
        i += 1
    return " and ".join(parts) if len(parts) < 3 else ", ".join(parts[:-1]) + " and " + parts[-1]


def describe(trigger: Trigger, actions: tuple[Action, ...], subject: str | None, *,
             on_surface: bool = False, them: str | None = None) -> str:
    """The one-sentence description of a rule."""
    return (f"{describe_trigger(trigger, subject, on_surface)}, I will "
            f"{describe_actions(actions, subject, them)}.")
