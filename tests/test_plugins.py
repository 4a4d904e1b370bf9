"""The registries are the single source of names: settings, scenario files, the CLI and the
ROS options read them, and every declared implementation loads with the right type."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from pydantic import ValidationError

from marcer.cli import build_parser, main
from marcer.config import ConfigError, Settings, load_settings
from marcer.language.backends import rule_parser_for
from marcer.language.llm import LlmBackend
from marcer.language.rulegen import draft_rule
from marcer.perception.base import PerceptionMode, create_mode
from marcer.plugins import LANGUAGE_BACKENDS, PERCEPTION_MODES, SPEECH_BACKENDS
from marcer.registry import Plugin, Plugins
from marcer.scenario.spec import Options, ScenarioError, load_scenario
from marcer.scene.detection import Detection
from marcer.speech.asr import Recognizer
from tests.conftest import SCENES

EXTENSION_POINTS = {"perception": PERCEPTION_MODES, "speech backend": SPEECH_BACKENDS,
                    "language": LANGUAGE_BACKENDS}


class Sonar(PerceptionMode):
    """A perception mode that no part of MARCER names: it sees nothing, twice a second."""

    default_rate_hz = 2.0

    def __init__(self, world: object, *, rate_hz: float | None = None):
        super().__init__(rate_hz)

    def detect(self) -> list[Detection]:
        """Nothing, ever."""
        return []


@pytest.fixture
def sonar(monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """'sonar' declared as a perception mode, a speech backend and a language backend, for
    one test (the registries hold no remove: a name, once declared, stays)."""
    for registry in EXTENSION_POINTS.values():
        monkeypatch.setitem(registry._items, "sonar",  # noqa: SLF001
                            Plugin("tests.test_plugins:Sonar", "a test's stand-in"))
    yield "sonar"


@pytest.mark.parametrize("what", EXTENSION_POINTS)
def test_each_default_is_declared(what: str) -> None:
    registry = EXTENSION_POINTS[what]
    assert registry.default in registry and len(registry) >= 2


def test_every_perception_mode_loads_as_a_mode_with_its_own_rate() -> None:
    rates = {n: PERCEPTION_MODES.load_class(n, PerceptionMode).default_rate_hz  # type: ignore[type-abstract]
             for n in PERCEPTION_MODES}
    assert rates == {"mocap": 10.0, "rgbd": 5.0}
    assert create_mode("mocap", object()).rate_hz == 10.0
    assert create_mode("mocap", object(), rate_hz=3.0).rate_hz == 3.0


def test_every_speech_backend_loads_as_a_recognizer() -> None:
    for name in SPEECH_BACKENDS:
        assert issubclass(SPEECH_BACKENDS.load_class(name, Recognizer), Recognizer)
    settings = Settings.model_validate({"speech": {"whisper_model": "/models/tiny"}})
    whisper = SPEECH_BACKENDS.load_class("whisper", Recognizer)
    assert whisper.options(settings.speech) == {"model_path": Path("/models/tiny")}
    assert SPEECH_BACKENDS.load_class("pocketsphinx", Recognizer).options(settings.speech) == {}


def test_every_language_backend_builds_a_rule_parser() -> None:
    assert rule_parser_for(Settings()) is draft_rule
    with pytest.raises(ValueError, match="llm_base_url"):
        rule_parser_for(Settings(language="llm"))
    llm = rule_parser_for(Settings(language="llm", llm_base_url="http://127.0.0.1:9/v1"))
    assert isinstance(llm, LlmBackend)  # built without a call to the server


def test_a_name_declared_once_is_accepted_wherever_names_are_read(sonar: str,
                                                                 write_yaml: Any) -> None:
    assert Settings(perception=sonar, language=sonar).perception == sonar
    assert Settings.model_validate({"speech": {"backend": sonar}}).speech.backend == sonar
    assert Options(perception=sonar).perception == sonar
    path = write_yaml("s.yaml", {"scene": str(SCENES / "blocks.yaml"),
                                 "options": {"perception": sonar}, "steps": [{"wait": 1}]})
    assert load_scenario(path).options.perception == sonar
    parser = build_parser()
    for argv in (["run", "--scene", "s.yaml", "--perception", sonar, "--language", sonar, "hi"],
                 ["listen", "--backend", sonar], ["ros", "perception", "--perception", sonar]):
        assert sonar in vars(parser.parse_args(argv)).values()
    mode = create_mode(sonar, object())
    assert isinstance(mode, Sonar) and mode.rate_hz == Sonar.default_rate_hz


def test_an_unknown_name_is_refused_naming_the_known_ones(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path, write_yaml: Any,
        capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(ValidationError, match=r"unknown perception mode 'sonar' \(known: "
                                              r"mocap, rgbd\)"):
        Settings(perception="sonar")
    with pytest.raises(ConfigError, match="^the options given: language: unknown language "
                                          "backend 'sonar'"):
        Settings().merged(language="sonar")
    monkeypatch.setenv("MARCER_PERCEPTION", "sonar")
    with pytest.raises(ConfigError, match="^MARCER_PERCEPTION: perception: unknown perception"):
        load_settings(tmp_path / "none.toml")
    monkeypatch.delenv("MARCER_PERCEPTION")
    toml = tmp_path / "marcer.toml"
    toml.write_text('[speech]\nbackend = "vosk"\n')
    with pytest.raises(ConfigError, match=f"^{toml}: speech.backend: unknown speech backend "
                                          r"'vosk' \(known: pocketsphinx, whisper\)"):
        load_settings(toml)
    toml.write_text('perception_mode = "rgbd"\n')
    with pytest.raises(ConfigError, match=f"^{toml}: perception_mode: unknown setting"):
        load_settings(toml)
    path = write_yaml("s.yaml", {"scene": str(SCENES / "blocks.yaml"),
                                 "options": {"perception": "sonar"}, "steps": [{"wait": 1}]})
    with pytest.raises(ScenarioError, match=r"options.perception: unknown perception mode "
                                            r"'sonar' \(known: mocap, rgbd\)"):
        load_scenario(path)
    # The CLI says which file or variable is wrong instead of a traceback.
    monkeypatch.setenv("MARCER_CONFIG", str(toml))
    assert main(["interpret", "--scene", str(SCENES / "blocks.yaml"), "hello"]) == 2
    assert f"marcer interpret: {toml}: perception_mode: unknown setting" in \
        " ".join(capsys.readouterr().err.split())


def test_a_registry_refuses_duplicates_and_bad_targets() -> None:
    things = Plugins("thing", default="dumps")
    things.declare("dumps", "json:dumps", "text from data")
    with pytest.raises(ValueError, match="thing 'dumps' is already registered"):
        things.declare("dumps", "json:loads")
    with pytest.raises(ValueError, match="not module:attribute"):
        things.declare("bare", "json.dumps")
    things.declare("missing", "json:no_such_function")
    with pytest.raises(ImportError, match="json:no_such_function"):
        things.load("missing")
    with pytest.raises(TypeError, match="thing 'dumps': json:dumps is not a PerceptionMode"):
        things.load_class("dumps", PerceptionMode)  # type: ignore[type-abstract]
    with pytest.raises(KeyError, match=r"unknown thing 'loads' \(known: dumps, missing\)"):
        things.load("loads")
    assert things.help() == "dumps (default): text from data; missing: "
    assert things.load("dumps") is json.dumps
