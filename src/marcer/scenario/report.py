"""Human-readable scenario results for the terminal."""

from __future__ import annotations

from rich.console import Console

from marcer.scenario.runner import ScenarioResult

_console = Console()


def print_result(result: ScenarioResult) -> None:
    """Print each step with a mark and its detail, then the verdict."""
    _console.print(f"[bold]{result.scenario}[/bold]", highlight=False)
    for step in result.steps:
        mark = "[green]✓[/green]" if step.passed else "[red]✗[/red]"
        extra = f"  reply: {step.reply!r}" if step.reply else ""
        _console.print(f"  {mark} {step.index:>2} {step.kind:<8} {step.detail}{extra}",
                       highlight=False)
    verdict = "[green]PASSED[/green]" if result.passed else "[red]FAILED[/red]"
    _console.print(f"  {verdict} in {result.sim_seconds:.1f} s simulated, "
                   f"{result.wall_seconds:.1f} s wall", highlight=False)
