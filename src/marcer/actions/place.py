"""place(place, xy=None): set the held object down on a place or object.

Task: manipulation/tasks/place.py.
"""

from marcer.actions.spec import HOLDING, PLACE, XY, ActionSpec, Arg, Effect, declare

SPEC = declare(ActionSpec(
    name="place", summary="put the held object on a place or object (optionally at x, y)",
    progress="Putting it on the {t}.", phrase="put it on {t}",
    args=(Arg("place", PLACE), Arg("xy", XY, keyword=True)), precondition=HOLDING,
    effect=Effect.ON_TARGET))
