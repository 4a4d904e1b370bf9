"""The Action Dispatcher: MARCER's state machine from action lists to executed, verified motion."""

from marcer.dispatch.dispatcher import ActionDispatcher, DispatchPorts, MotionPort, State
from marcer.dispatch.feedback import Feedback

__all__ = ["ActionDispatcher", "DispatchPorts", "Feedback", "MotionPort", "State"]
