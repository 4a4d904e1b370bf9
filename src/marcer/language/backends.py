"""Language backends by name: `grammar` (offline, deterministic) and `llm` (a server)."""

from __future__ import annotations

from marcer.config import Settings
from marcer.language.interpreter import RuleParser
from marcer.language.rulegen import draft_rule

BACKENDS = ("grammar", "llm")

def rule_parser_for(settings: Settings) -> RuleParser:
    """The rule generator the settings ask for: the grammar, or an LLM server."""
    if settings.language == "llm":
        if not settings.llm_base_url:
            raise ValueError("the llm language backend needs llm_base_url "
                             "(MARCER_LLM_BASE_URL)")
        from marcer.language.llm import LlmConfig, LlmRuleGenerator

        return LlmRuleGenerator(LlmConfig(settings.llm_base_url, settings.llm_model or "local"))
    return draft_rule
