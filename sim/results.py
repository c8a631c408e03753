"""What a simulation returns: the outputs, the timing and every mismatch found."""

from dataclasses import dataclass

import numpy as np

__all__ = ["Mismatch", "SimResult", "MISMATCH_KINDS"]

#: ``"bits"``: an output differs from the model; ``"missing"``: a vector's output never came;
#: ``"extra"``: an output came with no vector left to explain it; ``"budget"``: an output's float
#: error against the float64 reference is above the error budget; ``"protocol"``: an output
#: dropped valid or changed its payload while the consumer held ready low; ``"timing"``: the
#: unit's ``in_ready`` or ``out_valid`` left the lockstep pipeline's timing in some cycle (a
#: vector taken without room, held off with room, or delivered early or late: :mod:`sim.timing`).
MISMATCH_KINDS = ("bits", "missing", "extra", "budget", "protocol", "timing")


@dataclass(frozen=True)
class Mismatch:
    """One output that is wrong, missing or unexplained.

    Attributes
    ----------
    kind : one of :data:`MISMATCH_KINDS`
    index : int, the input vector it belongs to (-1 for an extra output)
    position : int, its place in the output stream (-1 for a missing output)
    a, n : tuple of 3 ints, the input codes (empty for an extra output)
    expected, got : tuple (x, y, z, flags) of ints, or None where there is none
    note : str, what else is known (the vector an output really belongs to, the error)
    """

    kind: str
    index: int
    position: int
    a: tuple
    n: tuple
    expected: tuple
    got: tuple
    note: str = ""

    def __str__(self):
        where = f"vector {self.index}" if self.index >= 0 else "no vector"
        pos = f" at output {self.position}" if self.position >= 0 else ""
        text = (f"{self.kind}: {where}{pos}, a={self.a} n={self.n}, expected {self.expected}, "
                f"got {self.got}")
        return f"{text} ({self.note})" if self.note else text


@dataclass(frozen=True)
class SimResult:
    """What came out of a simulation.

    Attributes
    ----------
    codes : (m, 3) int64, ``config.out_format``, every output in order of arrival
    flags : (m,) int64, the RTL's flag bits of each output
    indices : (m,) int64, the input vector each output should belong to (-1: none)
    accepted : (k,) int64, input vectors in the order the unit accepted them
    accepted_at, delivered_at : (k,) and (m,) int64, the cycle of each input and output
        transfer
    flushed : (j,) int64, accepted vectors whose outputs a reset discarded
    cycles : int, clock cycles simulated
    elapsed_s : float, wall time of the simulation run
    mismatches : tuple of Mismatch
    max_error : float, largest float error of a checked output (nan if none was checked)
    error_bound : float, largest bound it was checked against (nan if none)
    budget_note : str, outputs left out of the float check because the budget has no bound
        there (a format that could saturate), or ""
    record : (cycles,) uint8, each cycle's valid, ready and reset bits (:mod:`sim.timing`),
        or None
    """

    codes: np.ndarray
    flags: np.ndarray
    indices: np.ndarray
    accepted: np.ndarray
    accepted_at: np.ndarray
    delivered_at: np.ndarray
    flushed: np.ndarray
    cycles: int
    elapsed_s: float
    mismatches: tuple
    max_error: float
    error_bound: float
    budget_note: str = ""
    record: np.ndarray = None

    @property
    def cycles_per_s(self):
        return self.cycles / self.elapsed_s if self.elapsed_s > 0 else float("inf")

    @property
    def ok(self):
        """No mismatch of any kind."""
        return not self.mismatches

    def count(self, kind):
        """Mismatches of one kind."""
        return sum(1 for m in self.mismatches if m.kind == kind)

    def summary(self, *, limit=5):
        """A few lines: the counts, then the first ``limit`` mismatches."""
        lines = [f"{len(self.codes)} outputs, {len(self.accepted)} accepted, "
                 f"{len(self.flushed)} flushed, {self.cycles} cycles in {self.elapsed_s:.2f} s "
                 f"({self.cycles_per_s:.0f} cycles/s), {len(self.mismatches)} mismatches"]
        lines += [f"  {m}" for m in self.mismatches[:limit]]
        if len(self.mismatches) > limit:
            lines.append(f"  ... and {len(self.mismatches) - limit} more")
        return "\n".join(lines)
