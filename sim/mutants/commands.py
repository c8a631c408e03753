"""Planted bugs of the command line (see :mod:`sim.mutants`): each numeric argument check one
off at its edge, and the report's choice of the line it shows. Their tests try the exact edges
(``tests/tangent_unit/test_bounds.py``) and the rendered page."""

from .._mutant import planted

__all__ = ["MUTANTS", "KINDS"]

#: What this room's mutants plant, one word each for the table.
KINDS = ("argument bound", "report text")

_SIMULATE, _BUDGET = "tangent_unit/commands/simulate.py", "tangent_unit/commands/budget.py"
_BOUNDS = ("tests/tangent_unit/test_bounds.py",)

MUTANTS = (
    planted("cli-simulate-fewest-vectors", _SIMULATE,
            "if args.vectors < 1:", "if args.vectors <= 1:",
            "argument bound", "simulate refuses --vectors 1", tests=_BOUNDS),
    planted("cli-simulate-most-vectors", _SIMULATE,
            "if args.vectors > MAX_VECTORS:", "if args.vectors >= MAX_VECTORS:",
            "argument bound", "simulate refuses its own largest --vectors", tests=_BOUNDS),
    planted("cli-simulate-stall-zero", _SIMULATE,
            "if not 0 <= args.stall < 1:", "if not 0 < args.stall < 1:",
            "argument bound", "simulate refuses --stall 0 (no stalls)", tests=_BOUNDS),
    planted("cli-seed-zero", "tangent_unit/commands/_common.py",
            "if value < 0:", "if value <= 0:",
            "argument bound", "a seed of 0 refused", tests=_BOUNDS),
    planted("cli-budget-most-random", _BUDGET,
            "if args.random > MAX_RANDOM:", "if args.random > MAX_RANDOM + 1:",
            "argument bound", "budget takes one vector more than its memory bound allows",
            tests=_BOUNDS),
    planted("cli-budget-band-zero", _BUDGET,
            "if not 0.0 <= b < 1.0:", "if not 0.0 < b < 1.0:",
            "argument bound", "budget refuses the band |Ny| <= 0", tests=_BOUNDS),
    planted("cli-mutate-shortest-timeout", "tangent_unit/commands/mutate.py",
            "if args.timeout < 1:", "if args.timeout < 0:",
            "argument bound", "mutate takes a timeout of 0 seconds", tests=_BOUNDS),
    planted("demo-stress-first-line", "tangent_unit/demo.py",
            'stress_verdict = stress.strip().splitlines()[-1] if stress.strip() else ""',
            'stress_verdict = stress.strip().splitlines()[0] if stress.strip() else ""',
            "report text", "the report shows the stress suite's title, not its verdict",
            tests=("tests/tangent_unit/test_demo.py::"
                   "test_the_report_shows_the_stress_suites_verdict",)),
)
