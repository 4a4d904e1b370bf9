"""Error codes shared by every part, and the one short sentence the robot says for each."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum


class ErrorCode(StrEnum):
    """Why a command, rule or action did not succeed."""

    NOT_UNDERSTOOD = "NOT_UNDERSTOOD"
    UNKNOWN_OBJECT = "UNKNOWN_OBJECT"
    UNKNOWN_PLACE = "UNKNOWN_PLACE"
    AMBIGUOUS_REFERENCE = "AMBIGUOUS_REFERENCE"
    SAME_OBJECT = "SAME_OBJECT"
    NOT_GRASPABLE = "NOT_GRASPABLE"
    UNREACHABLE = "UNREACHABLE"
    NO_PLAN = "NO_PLAN"
    PLANNER_FAILED = "PLANNER_FAILED"
    MOTION_PLANNING_FAILED = "MOTION_PLANNING_FAILED"
    GRASP_FAILED = "GRASP_FAILED"
    PLACE_FAILED = "PLACE_FAILED"
    VERIFY_FAILED = "VERIFY_FAILED"
    PREEMPTED = "PREEMPTED"
    UNSAFE_RULE = "UNSAFE_RULE"
    RULE_REJECTED = "RULE_REJECTED"
    LLM_UNAVAILABLE = "LLM_UNAVAILABLE"
    NO_AUDIO_DEVICE = "NO_AUDIO_DEVICE"
    STORAGE_FAILED = "STORAGE_FAILED"
    HAND_FULL = "HAND_FULL"
    """An action that needs an empty hand while it holds something (what: the held object)."""
    NOT_HOLDING = "NOT_HOLDING"
    """An action that needs something, a sponge or a container in the hand without it (what:
    what it needs)."""
    ROBOT_FAULT = "ROBOT_FAULT"
    """A real (or simulated) arm's controller interface failed during a motion: the
    controller aborted or refused it, its joint states went silent, or the arm was not where
    the motion starts (what: which, in words)."""
    ONE_AT_A_TIME = "ONE_AT_A_TIME"
    """A pick of several objects at once ("grab the mug and the bowl"): the hand holds one
    (what: the person's words for them)."""


# {what} is the object, place or words involved; sentences stay short enough to speak.
_SENTENCES: dict[ErrorCode, str] = {
    ErrorCode.NOT_UNDERSTOOD: "Sorry, I did not understand {what}. Please say again.",
    ErrorCode.UNKNOWN_OBJECT: "I cannot see {what}.",
    ErrorCode.UNKNOWN_PLACE: "I do not know the place {what}.",
    ErrorCode.AMBIGUOUS_REFERENCE: "Which {what} do you mean?",
    ErrorCode.SAME_OBJECT: "I cannot put {what} on itself.",
    ErrorCode.NOT_GRASPABLE: "I cannot grasp {what}.",
    ErrorCode.UNREACHABLE: "I cannot reach {what}.",
    ErrorCode.NO_PLAN: "I cannot find a way to make {what} true.",
    ErrorCode.PLANNER_FAILED: "My task planner {what}, so I did not move. Please ask again.",
    ErrorCode.MOTION_PLANNING_FAILED: "I cannot find a safe motion to {what}.",
    ErrorCode.GRASP_FAILED: "I failed to grasp {what}.",
    ErrorCode.PLACE_FAILED: "I failed to place the object on {what}.",
    ErrorCode.VERIFY_FAILED: "Something went wrong: {what} is not where I expected.",
    ErrorCode.PREEMPTED: "Stopped {what}.",
    ErrorCode.UNSAFE_RULE: "I cannot accept that rule: {what}.",
    ErrorCode.RULE_REJECTED: "Okay, I dropped the rule {what}.",
    ErrorCode.LLM_UNAVAILABLE: "The language model is unavailable, so I used {what}.",
    ErrorCode.NO_AUDIO_DEVICE: "There is no microphone: {what}.",
    ErrorCode.STORAGE_FAILED: ("I cannot save rules right now: the data folder is {what}. "
                               "Your rules keep running; I will save them when I can."),
    ErrorCode.HAND_FULL: "I am already holding {what}.",
    ErrorCode.NOT_HOLDING: "I need to hold {what} first.",
    ErrorCode.ROBOT_FAULT: "I stopped the arm: {what}.",
    ErrorCode.ONE_AT_A_TIME: "I can hold only one thing at a time, not {what}.",
}

_DEFAULT_WHAT: dict[ErrorCode, str] = {
    ErrorCode.NOT_UNDERSTOOD: "that",
    ErrorCode.UNKNOWN_OBJECT: "that object",
    ErrorCode.UNKNOWN_PLACE: "you named",
    ErrorCode.AMBIGUOUS_REFERENCE: "one",
    ErrorCode.SAME_OBJECT: "an object",
    ErrorCode.NOT_GRASPABLE: "that object",
    ErrorCode.UNREACHABLE: "that",
    ErrorCode.NO_PLAN: "that goal",
    ErrorCode.PLANNER_FAILED: "failed",
    ErrorCode.MOTION_PLANNING_FAILED: "do that",
    ErrorCode.GRASP_FAILED: "the object",
    ErrorCode.PLACE_FAILED: "the target",
    ErrorCode.VERIFY_FAILED: "an object",
    ErrorCode.PREEMPTED: "the current action",
    ErrorCode.UNSAFE_RULE: "it is not allowed",
    ErrorCode.RULE_REJECTED: "",
    ErrorCode.LLM_UNAVAILABLE: "the built-in grammar",
    ErrorCode.NO_AUDIO_DEVICE: "check that one is connected",
    ErrorCode.STORAGE_FAILED: "not writable",
    ErrorCode.HAND_FULL: "something",
    ErrorCode.NOT_HOLDING: "something",
    ErrorCode.ROBOT_FAULT: "its controller reported a fault",
    ErrorCode.ONE_AT_A_TIME: "several things",
}


def default_what(code: ErrorCode) -> str:
    """The words a sentence uses when nothing more specific can be said."""
    return _DEFAULT_WHAT[code]


def sentence(code: ErrorCode, what: str | None = None) -> str:
    """The spoken sentence for an error code, naming the object or place involved."""
    text = _SENTENCES[code].format(what=what if what else _DEFAULT_WHAT[code])
    return " ".join(text.split()).replace(" .", ".")


@dataclass(frozen=True)
class Failure:
    """A failure as a value: the code, what it concerns, and a detail for logs."""

    code: ErrorCode
    what: str = ""
    detail: str = ""

    @property
    def sentence(self) -> str:
        """What the robot says about this failure."""
        return sentence(self.code, self.what or None)
