"""The parser's failure: an error code, the words or object involved, and the candidates when
the words fit several things (then the person is asked which)."""

from __future__ import annotations

from marcer.errors import ErrorCode


class ParseError(ValueError):
    """An utterance the grammar does not cover, or whose words name nothing known."""

    def __init__(self, code: ErrorCode, what: str, candidates: list[str] | None = None,
                 words: str = ""):
        self.code, self.what, self.candidates, self.words = code, what, candidates or [], words
        super().__init__(f"{code.value}: {what}")
