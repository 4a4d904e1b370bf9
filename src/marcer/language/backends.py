"""Language backends (declared in `marcer.plugins`): each builds a rule generator from Settings.

`grammar` is offline and deterministic; `llm` sends every command through MARCER's three
stages on an OpenAI-compatible server (stop, questions, rule edits and answers stay with the
grammar), and falls back to the grammar when the server fails.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import cast

from marcer.config import Settings
from marcer.language.interpreter import RuleParser
from marcer.language.rulegen import draft_rule
from marcer.plugins import LANGUAGE_BACKENDS

BackendFactory = Callable[[Settings], RuleParser]


def grammar(settings: Settings) -> RuleParser:
    """The built-in grammar's rule generator."""
    return draft_rule


def llm(settings: Settings) -> RuleParser:
    """MARCER's three LLM stages, for every command, on the server the settings name."""
    if not settings.llm_base_url:
        raise ValueError("the llm language backend needs llm_base_url (MARCER_LLM_BASE_URL)")
    from marcer.language.llm import LlmBackend, LlmConfig

    return LlmBackend(LlmConfig(settings.llm_base_url, settings.llm_model or "local"))


def rule_parser_for(settings: Settings) -> RuleParser:
    """The Interpreter's parser of the language backend the settings choose."""
    factory = LANGUAGE_BACKENDS.load(settings.language)
    if not callable(factory):
        raise TypeError(f"language backend {settings.language!r}: "
                        f"{LANGUAGE_BACKENDS[settings.language].target} is not callable")
    return cast(BackendFactory, factory)(settings)
