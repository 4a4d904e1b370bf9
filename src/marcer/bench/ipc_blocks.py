"""IPC-2000 blocks-strips-typed instances: the track-1 typed domain and seeded random problems.

There is no copy of the competition files offline, so this writes problems in their form
(upper-case block names, `(:INIT ...)`, `(:goal (AND (ON ...)))` naming every tower of the
goal) at the competition's sizes. `python -m marcer.bench.ipc_blocks DIR` rewrites the set
kept in `bench/data/ipc-blocks`; the same seed always gives the same files.
"""

from __future__ import annotations

import random
import string
import sys
from importlib import resources
from pathlib import Path

SIZES = range(4, 31)
PER_SIZE = 3
SEED = 2000

DOMAIN = """(define (domain BLOCKS)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x - block ?y - block)
               (ontable ?x - block)
               (clear ?x - block)
               (handempty)
               (holding ?x - block))

  (:action pick-up
    :parameters (?x - block)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))

  (:action put-down
    :parameters (?x - block)
    :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))

  (:action stack
    :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))

  (:action unstack
    :parameters (?x - block ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty))
                 (not (on ?x ?y)))))
"""


def block_names(n: int) -> list[str]:
    """A, B, ..., Z, then AA, AB, ... as far as n blocks need."""
    letters = string.ascii_uppercase
    return [letters[i] if i < 26 else letters[i // 26 - 1] + letters[i % 26] for i in range(n)]


def _towers(names: list[str], rng: random.Random) -> list[list[str]]:
    """A random arrangement: the blocks shuffled and cut into towers (bottom first)."""
    order = names[:]
    rng.shuffle(order)
    towers: list[list[str]] = [[order[0]]]
    for name in order[1:]:
        # Mostly stack: IPC states have a few tall towers rather than many singletons.
        if rng.random() < 0.75:
            towers[-1].append(name)
        else:
            towers.append([name])
    return towers


def problem_text(n: int, index: int, seed: int = SEED) -> str:
    """The problem BLOCKS-n-index: a random start and a random goal arrangement."""
    rng = random.Random(f"{seed}-{n}-{index}")
    names = block_names(n)
    start, goal = _towers(names, rng), _towers(names, rng)
    init = []
    for tower in start:
        init.append(f"(ONTABLE {tower[0]})")
        init += [f"(ON {top} {below})" for below, top in zip(tower, tower[1:], strict=False)]
        init.append(f"(CLEAR {tower[-1]})")
    init.append("(HANDEMPTY)")
    on = [f"(ON {top} {below})" for tower in goal
          for below, top in zip(tower, tower[1:], strict=False)]
    objects = names[:]
    rng.shuffle(objects)
    return (f"(define (problem BLOCKS-{n}-{index})\n(:domain BLOCKS)\n"
            f"(:objects {' '.join(objects)} - block)\n(:INIT {' '.join(init)})\n"
            f"(:goal (AND {' '.join(on)}))\n)\n")


def instance_name(n: int, index: int) -> str:
    """The file name of a problem, as in the competition set."""
    return f"probBLOCKS-{n}-{index}.pddl"


def data_dir() -> Path:
    """Where the generated set is kept inside the package."""
    return Path(str(resources.files("marcer.bench") / "data" / "ipc-blocks"))


def instances(max_blocks: int = max(SIZES)) -> list[tuple[int, Path]]:
    """(blocks, problem file) of the kept set up to a size, smallest first."""
    return [(n, data_dir() / instance_name(n, k)) for n in SIZES if n <= max_blocks
            for k in range(PER_SIZE)]


def write_set(out: Path, seed: int = SEED) -> int:
    """Write domain.pddl and every problem into a folder; return how many problems."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "domain.pddl").write_text(DOMAIN)
    for n in SIZES:
        for k in range(PER_SIZE):
            (out / instance_name(n, k)).write_text(problem_text(n, k, seed))
    return len(SIZES) * PER_SIZE


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else data_dir()
    print(f"wrote {write_set(target)} problems to {target}")
