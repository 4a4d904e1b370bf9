"""Edges depend on the core, never the reverse: checked on src/marcer's import graph."""

from __future__ import annotations

from pathlib import Path

from tests.conftest import ROOT
from tests.import_graph import Import, read_graph, unclassified, violations

SRC = ROOT / "src"


def test_every_module_has_a_layer() -> None:
    # A new package must be put in a layer (tests/import_graph.py) before its imports count.
    graph = read_graph(SRC)
    assert len(graph) > 100 and unclassified(graph) == []


def test_the_core_imports_no_edge_and_the_wired_parts_no_system() -> None:
    assert violations(read_graph(SRC)) == []


def test_the_graph_holds_lazy_and_type_only_imports() -> None:
    # The reader must see what the rules are about: the System imports speech inside a
    # function, and the CLI imports Settings only under TYPE_CHECKING.
    graph = read_graph(SRC)
    assert "marcer.speech.part" in {i.imported for i in graph["marcer.system"]}
    assert "marcer.config" in {i.imported for i in graph["marcer.cli"]}


def test_a_core_module_importing_an_edge_is_named_with_what_it_imports() -> None:
    graph = {"marcer.language.parser": [Import("marcer.language.parser", "marcer.sim.world", 7)],
             "marcer.sim.world": [Import("marcer.sim.world", "marcer.scene.layout", 3)],
             "marcer.planning.engines": [Import("marcer.planning.engines", "pybullet", 12)],
             "marcer.speech.pipeline": [Import("marcer.speech.pipeline", "marcer.system", 30)],
             "marcer.manipulation.motion": [Import("marcer.manipulation.motion",
                                                   "marcer.ui.web", 5)]}
    assert violations(graph) == [
        "marcer.language.parser imports marcer.sim.world (line 7): the core (language) "
        "imports only the core, not sim",
        "marcer.manipulation.motion imports marcer.ui.web (line 5): manipulation imports "
        "only the core and sim, not ui",
        "marcer.planning.engines imports pybullet (line 12): the core (planning) imports no "
        "edge library",
        "marcer.speech.pipeline imports marcer.system (line 30): speech is wired by the "
        "System and talks to it through ports",
    ]


def test_imports_inside_functions_type_checking_and_relative_ones_are_read(
        tmp_path: Path) -> None:
    files = {
        "marcer/__init__.py": "",
        "marcer/scene/__init__.py": "",
        "marcer/scene/graph.py": (
            "from typing import TYPE_CHECKING\n"
            "if TYPE_CHECKING:\n"
            "    from marcer.ui.web import App\n"
            "def draw():\n"
            "    from marcer.speech import audio\n"
            "    from ..perception import rgbd\n"),
        "marcer/ui/__init__.py": "",
        "marcer/ui/web.py": "from marcer.scene.graph import draw\n",
        "marcer/speech/__init__.py": "",
        "marcer/speech/audio.py": "",
        "marcer/perception/__init__.py": "",
        "marcer/perception/rgbd.py": "from . import audio_free\n",
    }
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    found = violations(read_graph(tmp_path))
    assert found == [
        "marcer.scene.graph imports marcer.perception.rgbd (line 6): the core (scene) imports "
        "only the core, not perception",
        "marcer.scene.graph imports marcer.speech.audio (line 5): the core (scene) imports "
        "only the core, not speech",
        "marcer.scene.graph imports marcer.ui.web (line 3): the core (scene) imports only "
        "the core, not ui",
    ]
