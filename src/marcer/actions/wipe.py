"""wipe(surface): sweep the held sponge over a surface. Task: manipulation/tasks/wipe.py."""

from marcer.actions.spec import HOLDING_SPONGE, SURFACE, ActionSpec, Arg, Effect, declare

SPEC = declare(ActionSpec(
    name="wipe", summary="wipe a surface with the held sponge", progress="Wiping the {t}.",
    phrase="wipe {t}", args=(Arg("surface", SURFACE),), precondition=HOLDING_SPONGE,
    effect=Effect.KEEPS_HOLD))
