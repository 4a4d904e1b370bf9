"""The parser's failure: an error code, the words or object involved, and the candidates when
the words fit several things (then the person is asked which)."""

from __future__ import annotations

from marcer.errors import ErrorCode


class ParseError(ValueError):
    """An utterance the grammar does not cover, or whose words name nothing known."""

    def __init__(self, code: ErrorCode, what: str, candidates: list[str] | None = None,
                 words: str = "", fixed: bool = False):
        self.code, self.what, self.candidates, self.words = code, what, candidates or [], words
        self.fixed = fixed
        """`what` is the system's own fixed phrase ("a sponge"), not words from the utterance,
        so the reply may quote it."""
        super().__init__(f"{code.value}: {what}")
