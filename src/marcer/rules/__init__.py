"""Trigger-action rules: the rule model, safe rule programs, the Rule Monitor and its store."""

from marcer.rules.model import (
    EventKind,
    NoTrigger,
    Repeat,
    Rule,
    RuleEvent,
    TimeTrigger,
    Trigger,
    ZoneTimeTrigger,
    ZoneTrigger,
    default_repeat,
    trigger_from_json,
)
from marcer.rules.monitor import RuleMonitor
from marcer.rules.program import ProgramResult, condition_holds, run
from marcer.rules.sandbox import API, Program, UnsafeRuleError, check, validate
from marcer.rules.store import RuleStore, StoreError, default_path
from marcer.rules.ticking import Firing
from marcer.rules.timers import RuleState, day_seconds

__all__ = ["API", "EventKind", "Firing", "NoTrigger", "Program", "Repeat", "Rule", "RuleEvent",
           "RuleMonitor", "RuleState", "RuleStore", "ProgramResult", "StoreError", "TimeTrigger",
           "Trigger", "UnsafeRuleError", "ZoneTimeTrigger", "ZoneTrigger", "check",
           "condition_holds", "day_seconds", "default_path", "default_repeat", "run",
           "trigger_from_json", "validate"]
