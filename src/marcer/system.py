"""The one place that wires the parts together and owns the tick.

tick(): drain events → perceive → update the scene graph → rule monitor → dispatcher →
physics step → clock. Threads (audio, web server) only push events with submit() and read
snapshots; they never touch PyBullet.
"""

from __future__ import annotations

import logging
import queue
import time
from dataclasses import dataclass
from typing import Any

from marcer.actions import Action
from marcer.clock import SimClock, parse_start_time
from marcer.config import Settings
from marcer.conversation import respond
from marcer.dispatch import ActionDispatcher, DispatchPorts, Feedback
from marcer.errors import ErrorCode, sentence
from marcer.events import (
    Approve,
    Audio,
    Event,
    Execute,
    Hypotheses,
    MoveObject,
    RequireExecute,
    Say,
)
from marcer.language.approval import ApprovalSession
from marcer.language.backends import rule_parser_for
from marcer.language.intents import Interpretation
from marcer.language.interpreter import Interpreter
from marcer.manipulation.manipulator import Manipulator
from marcer.manipulation.sim_motion import SimMotion
from marcer.perception import Tracker, create_mode
from marcer.planning.goals import Goal
from marcer.rules import RuleMonitor, RuleStore
from marcer.rules.model import EventKind, RuleEvent
from marcer.rules.pending import StoreFault
from marcer.scene.graph import SceneGraph
from marcer.scene.layout import Layout, ZoneBox
from marcer.scene.relations import Relations
from marcer.scene.spec import SceneSpec
from marcer.sim.person import MoveError, move_object
from marcer.sim.world import TIME_STEP_S, World

__all__ = ["MoveError", "Outcome", "System"]
log = logging.getLogger("marcer")

IDLE_SPEED_M_S = 0.01
"""Objects slower than this count as at rest when deciding the system is idle."""
STALE_AFTER_S = 1.0
"""With no perception frame for this long the belief is stale: ten missed mocap frames,
five rgbd ones, far past a frame's normal jitter but before a rule would act on old poses."""
CAMERA_STOPPED = ("My camera stopped sending images, so I will not act on what I saw "
                  "until it is back.")
CAMERA_BACK = "My camera is back."
VANISHED = "I can no longer see the {}, so I have taken it out of what I know."
"""Said when the cameras show an object's place empty (the tracker's `vanished`)."""
STORAGE_BACK = "I can save rules again, and I have saved your changes."
STORE_RETRY_S = 1.0
"""While the rule store cannot save, retry this often (simulated s) even if nothing changes."""

DRAFT_KEY = "pending_draft"
"""The store's meta key naming the rule draft that waits for approval."""


def restore_report(store: RuleStore, now_s: float) -> list[str]:
    """At start-up: log firings a crash cut off as failed and drop a draft left unanswered;
    return what to tell the person."""
    out = []
    cut = store.open_firings()
    if cut:
        store.write(events=[RuleEvent(EventKind.FAILED, rule, now_s, firing,
                                      ErrorCode.PREEMPTED.value, "interrupted by a restart")
                            for rule, firing in cut])
        names = ", ".join(sorted({rule for rule, _ in cut}))
        log.warning("restart: %d rule firings were cut off (%s)", len(cut), names)
        out.append(f"I was restarted while carrying out rule {names}; I did not finish it "
                   "and will not repeat it.")
    draft = store.get_meta(DRAFT_KEY)
    if draft is not None:
        store.write(events=[RuleEvent(EventKind.DROPPED, draft, now_s, None, None,
                                      "draft not approved before a restart")])
        store.set_meta(DRAFT_KEY, None)
        log.warning("restart: dropped the unapproved rule draft %s", draft)
        out.append(f"I was restarted before you approved the rule {draft}, so I dropped "
                   "it; say it again to redraft it.")
    return out


@dataclass
class Outcome:
    """What the last command, rule or action ended with, as the person is told."""

    error: ErrorCode | None = None
    reply: str = ""
    intent: dict[str, Any] | None = None
    """The last utterance's interpretation (goal literals, rule draft, ...)."""


class System:
    """The whole robot system for one scene, advanced one physics step per tick."""

    def __init__(self, spec: SceneSpec, settings: Settings | None = None,
                 layout: Layout | None = None, realtime: bool = False,
                 rule_store: RuleStore | None = None):
        self.settings = settings or Settings()
        self.spec = spec
        self.layout = layout or Layout(spec)
        self.world = World(spec, layout=self.layout, reuse_still_frames=True)
        self.clock = SimClock(start=parse_start_time(self.settings.start_time))
        self.events: queue.Queue[Event] = queue.Queue()
        self.outcome = Outcome()
        self.replies: list[str] = []
        """Everything said to the person, in order (the UI shows them; speech speaks them)."""
        self.feedback: list[Feedback] = []
        """Every dispatcher report, in order (the UI and speech read these too)."""
        from marcer.speech.part import SpeechPart  # the edge: audio in, voice out

        self.speech = SpeechPart(self, self.settings)
        """Speech through its ports (graph, interpreter, say, report); speaks every reply."""
        self.graph = SceneGraph(spec, self.layout)
        self.perception = create_mode(self.settings.perception, self.world,
                                      rate_hz=self.settings.perception_rate_hz)
        self.tracker = Tracker()
        self.tracker.seed(self.graph.detections())
        self.motion = SimMotion(self.world, Manipulator(spec, self.layout,
                                                               seed=self.settings.seed))
        self.motion.on_look = self._look_closely
        self.dispatcher = ActionDispatcher(DispatchPorts(
            self.motion, self.graph, perceive=self.perceive, publish=self._on_feedback,
            refresh=self.refresh_belief))
        self.interpreter = Interpreter(self.graph, wake_word=self.settings.wake_word,
                                       rule_parser=rule_parser_for(self.settings))
        self.rules = RuleMonitor(rule_store, log_cap=self.settings.event_log_cap,
                                 prune_every_s=self.settings.prune_interval_s)
        """The Rule Monitor; with a store, rules and timers survive restarts."""
        self.approval = ApprovalSession(self.rules, self.graph)
        self._draft_saved: object | None = None
        self._store_retry_s = 0.0
        if rule_store is not None:
            rule_store.on_fault(self._on_store_fault)
            for text in restore_report(rule_store, self.clock.sim_s):
                self._reply(text)
        self._firings: dict[int, int] = {}
        """Dispatcher job id → the rule firing it carries out."""
        self.realtime = realtime
        """Pace ticks to wall time (demo) instead of running as fast as possible."""
        self._wall_start: float | None = None
        self._frame_s = 0.0
        """When perception last delivered a frame (simulated seconds)."""

    # -- inputs ---------------------------------------------------------------------------
    def submit(self, event: Event) -> None:
        """Queue an event from any thread; it is handled at the start of the next tick."""
        self.events.put(event)

    # -- the loop -------------------------------------------------------------------------
    def tick(self) -> None:
        """Advance everything by one simulation step."""
        self._drain_events()
        if self.perception.due(self.clock.sim_s):
            self.perceive(paced=True)
        self._mark_stale()
        for firing in self.rules.tick(self.clock.sim_s, self.clock.now, self.graph,
                                      busy=self.dispatcher.busy):
            job = self.dispatcher.submit(list(firing.actions), source=f"rule {firing.rule}")
            self._firings[job] = firing.id
        self._retry_store()
        self.dispatcher.step(TIME_STEP_S)
        self.world.step()
        self.clock.advance(TIME_STEP_S)

    def perceive(self, paced: bool = False) -> None:
        """Take a perception frame into the scene graph (now, or as the mode's rate allows)."""
        if not paced:
            self.perception.due(self.clock.sim_s)  # restarts the mode's rate from now
        held_now = self.graph.held()
        hand = self.world.robot.ee_pose().position
        if held_now:
            self.tracker.carry(held_now, hand, self.clock.sim_s)
        try:
            frame = self.perception.detect()
        except OSError as exc:  # a sensor that stopped delivering (device error, read timeout)
            log.warning("perception: no frame at %.2f s (%s)", self.clock.sim_s, exc)
            return
        self._frame_s = self.clock.sim_s
        detections = self.tracker.update(frame, self.clock.sim_s,
                                         keep=[held_now] if held_now else [], hand=hand,
                                         views=self.perception.views())
        self.graph.update(detections, self.clock.sim_s)
        for name in self.tracker.vanished:
            log.info("perception: %s is gone from where it was", name)
            self._reply(VANISHED.format(name))
        self.tracker.vanished.clear()
        held = self.motion.holding()
        if held != self.graph.held() and (held is None or held in self.graph.objects()):
            self.graph.set_held(held)

    def refresh_belief(self, what: str = "") -> None:
        """Look again with care (after a failure about `what`): a close look at it, then as
        many frames as the tracker needs to drop what the cameras now see through, so that
        what fell is found where it lies."""
        if what:
            self._look_closely(what)
        for _ in range(self.tracker.miss_frames):
            self.perceive()

    def _look_closely(self, name: str) -> None:
        """A close look (the wrist camera's, in rgbd) at an object about to be grasped or just
        placed; the next frame fuses it. Mocap does nothing."""
        if name in self.graph.objects():
            self.perception.look_closely(self.graph.object(name).position)

    def _mark_stale(self) -> None:
        """Flag the belief stale when frames stop, and tell the person once each way."""
        stale = self.clock.sim_s - self._frame_s > STALE_AFTER_S
        if stale == self.graph.stale:
            return
        self.graph.stale = stale
        log.warning("perception: belief %s at %.2f s", "stale" if stale else "fresh again",
                    self.clock.sim_s)
        self._reply(CAMERA_STOPPED if stale else CAMERA_BACK)

    def _on_store_fault(self, fault: StoreFault | None) -> None:
        """Tell the person once when rules stop being saved, and once when they are again."""
        self._reply(STORAGE_BACK if fault is None
                    else sentence(ErrorCode.STORAGE_FAILED, str(fault.kind)))

    def _retry_store(self) -> None:
        store = self.rules.store
        if store is None or store.fault is None or self.clock.sim_s < self._store_retry_s:
            return
        self._store_retry_s = self.clock.sim_s + STORE_RETRY_S
        store.flush()

    def _on_feedback(self, fb: Feedback) -> None:
        self.feedback.append(fb)
        if fb.message:
            self._reply(fb.message)
        if fb.done:
            self.outcome = Outcome(error=fb.error, reply=fb.message, intent=self.outcome.intent)
            firing = self._firings.pop(fb.job, None)
            if firing is not None:
                self.rules.finished(firing, fb.error)

    # -- commands in code (language builds on these) --------------------------------------
    def do(self, actions: list[Action], source: str = "command") -> int:
        """Queue primitive actions for the dispatcher; returns the job id."""
        return self.dispatcher.submit(actions, source)

    def achieve(self, goal: Goal, source: str = "command") -> int:
        """Queue a goal: it is task-planned, executed and verified."""
        return self.dispatcher.submit([Action("achieve", goal=goal)], source)

    def stop(self) -> None:
        """Preempt whatever the robot is doing, and drop queued rule firings."""
        self.rules.cancel()
        self.dispatcher.stop()

    @property
    def action_log(self) -> list[tuple[str, ...]]:
        """Every primitive action executed to the end, in order."""
        return [tuple(a.to_json()) for a in self.dispatcher.log]

    def advance(self, seconds: float) -> None:
        """Tick for a span of simulated time."""
        for _ in range(max(0, round(seconds / TIME_STEP_S))):
            self.tick()
        if self.realtime:
            self._pace()

    def _pace(self) -> None:
        now = time.monotonic()
        if self._wall_start is None:
            self._wall_start = now - self.clock.sim_s
        ahead = self.clock.sim_s - (now - self._wall_start)
        if ahead > 0:
            time.sleep(ahead)

    def is_idle(self) -> bool:
        """Nothing queued, no action running, and the objects at rest."""
        return (self.events.empty() and not self.dispatcher.busy and self.rules.idle()
                and self.world.max_object_speed() < IDLE_SPEED_M_S)

    def run_until_idle(self, timeout_s: float) -> bool:
        """Tick until idle or until timeout_s passes; return whether it became idle."""
        end = self.clock.sim_s + timeout_s
        while self.clock.sim_s < end:
            self.advance(0.05)
            if self.is_idle():
                return True
        return self.is_idle()

    def _drain_events(self) -> None:
        while True:
            try:
                event = self.events.get_nowait()
            except queue.Empty:
                return
            self._handle(event)

    def _handle(self, event: Event) -> None:
        if isinstance(event, MoveObject):
            self.move_object(event.object, event.to)
        elif isinstance(event, Execute):
            self.dispatcher.execute()
        elif isinstance(event, RequireExecute):
            self.dispatcher.require_execute = event.on
        elif isinstance(event, Say):
            self.say(event.text)
        elif isinstance(event, Approve):
            self.say(event.text, approval=True)
        elif isinstance(event, Audio):
            self.speech.on_audio(event.path)  # wake word → ASR → best interpretable → say()
        elif isinstance(event, Hypotheses):
            self.speech.on_hypotheses(event)  # the always-on microphone's n-best → say()

    # -- language -------------------------------------------------------------------------
    def say(self, text: str, approval: bool = False) -> Interpretation:
        """Interpret an utterance and act on it at once (call from the tick thread).

        With approval, the text answers the pending rule draft whatever it looks like.
        """
        r = respond(text, self.interpreter, self, approval=approval)
        self.outcome = Outcome(error=r.error, reply=r.text, intent=r.intent)
        self._reply(r.text)
        self._save_draft()
        return r.interpretation

    def report(self, error: ErrorCode | None, reply: str) -> None:
        """Make an outcome that no utterance carried (an error, or None for a question such as
        speech's "Did you say …?") and tell the person."""
        self.outcome = Outcome(error=error, reply=reply)
        self._reply(reply)

    def _reply(self, text: str) -> None:
        """Say something to the person: kept for the UI and spoken."""
        self.replies.append(text)
        self.speech.speak(text)

    def _save_draft(self) -> None:
        """Note the pending draft's name in the store, so a restart can say it was dropped."""
        draft = self.approval.pending
        if draft is self._draft_saved or self.rules.store is None:
            return
        self._draft_saved = draft
        self.rules.store.set_meta(DRAFT_KEY, None if draft is None else draft.name)

    def now_s(self) -> float:
        """Simulated seconds: the clock rules count from."""
        return self.clock.sim_s

    # -- truth (tests and scenario expectations) -----------------------------------------
    def relations(self) -> Relations:
        """Physical relations over the true state right now."""
        return Relations(self.layout, self.world.state(), zones=self.world.zones)

    # -- the person acting on the world --------------------------------------------------
    def set_zone(self, name: str, center: tuple[float, float],
                 size: tuple[float, float, float], on: str | None = None) -> ZoneBox:
        """Create, move or resize a zone in the scene graph, the world and the planning copy."""
        zone = self.graph.set_zone(name, center, size, on)
        self.world.set_zone(zone)
        self.motion.set_zone(zone)
        return zone

    def remove_zone(self, name: str) -> None:
        """Delete a zone from the scene graph, the world and the planning copy."""
        self.graph.remove_zone(name)
        self.world.remove_zone(name)
        self.motion.remove_zone(name)

    def move_object(self, name: str, to: str | tuple[float, float]) -> None:
        """Move an object as a person would: onto a place at a free spot, or onto an object."""
        move_object(self.world, self.layout, name, to)

    def close(self) -> None:
        """Stop the microphone; release the simulator and the planning copy."""
        self.speech.close()
        self.motion.close()
        self.world.close()
