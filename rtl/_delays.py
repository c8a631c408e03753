"""Delay lines in memory: how a timing-closed unit with ``Config.delays = "memory"`` carries
a value over the cycles between two of its uses (pure Python; the builder reads it).

A timing-closed pipeline never stalls, so a value that is read in cycle ``a`` and next in
cycle ``b`` is the same value ``b - a`` cycles later: a *segment*. A chain of ``b - a``
registers carries it (``Config.delays = "registers"``). Here a segment may instead go
through a memory that one free-running counter addresses: written in cycle ``a + pad``
(after ``pad`` chain registers), read ``m - 1`` cycles later into the memory's own read
register, so that it comes out in cycle ``b - 1``, and loaded into a register of its own for
cycle ``b`` (its readers read a register, as they read a chain's last; a block RAM's output
goes through one more register before any logic). ``m = b - 1 - (a + pad) >= 2``.

Segments of about the same length share one memory (its word is their concatenation; the
shorter go through ``pad`` registers first, so that all of them have the memory's delay).
Which memories to make is the least cost over the segments sorted by length (a dynamic
program over where a memory's segments start): a segment left in registers costs its
``b - a`` registers a bit; one in a memory costs its ``pad`` registers and its read register
a bit, and each 16-bit column of the memory's word (the iCE40 block RAM's widest word)
:data:`COLUMN_COST` registers. The columns, with the unit's ROMs, fit the UP5K's
:data:`BLOCK_RAMS`: where the least cost would take more, it is the least cost within them.
"""

from dataclasses import dataclass

__all__ = ["Segment", "DelayMemory", "delay_memories", "rom_blocks", "COLUMN_COST",
           "COLUMN_BITS", "MIN_DELAY", "BLOCK_RAMS"]

#: The widest word of one iCE40 block RAM (SB_RAM40_4K, 256 x 16): a memory's word takes
#: ``ceil(width / COLUMN_BITS)`` of them.
COLUMN_BITS = 16
#: What a column of memory counts for, in registers. The UP5K has 30 block RAMs beside its
#: 5280 logic cells; the price makes the presets that ask for memory delays fit both (floor's
#: timing-closed form: 21 columns beside its ROM's 6 blocks).
COLUMN_COST = 32
#: The block RAMs of the UP5K, the smallest device the memories are made for: the delays'
#: columns take at most what the unit's ROMs leave of them (:func:`rom_blocks`).
BLOCK_RAMS = 30
#: The shortest delay a memory gives: a read register behind a write (a memory written and
#: read in the same cycle at one address would need a bypass).
MIN_DELAY = 2


@dataclass(frozen=True)
class Segment:
    """Value ``value`` read in cycle ``start`` and next in cycle ``end``, carried through a
    memory: ``pad`` chain registers (cycles ``start + 1 .. start + pad``), then bits
    ``offset .. offset + width - 1`` of the memory's word, then a register for ``end``."""

    value: str
    start: int
    end: int
    pad: int
    offset: int
    width: int


@dataclass(frozen=True)
class DelayMemory:
    """A memory of ``depth`` words (a power of two, at least ``delay``) of ``width`` bits that
    gives each of its ``segments`` a delay of ``delay`` cycles (write to read register)."""

    delay: int
    depth: int
    width: int
    segments: tuple


def rom_blocks(entries, width):
    """The iCE40 block RAMs (SB_RAM40_4K) of a ROM of ``entries`` words of ``width`` bits, as
    Yosys maps it: a block holds 256 x 16, 512 x 8, 1024 x 4 or 2048 x 2 bits, the deepest
    ROMs in blocks of 2048 words (a bound: Yosys may drop a bit that no word sets).

    >>> rom_blocks(1024, 16), rom_blocks(1024, 17), rom_blocks(4096, 18)
    (4, 5, 18)
    """
    for depth, bits in ((256, 16), (512, 8), (1024, 4), (2048, 2)):
        if entries <= depth:
            return -(-width // bits)
    return -(-entries // 2048) * -(-width // 2)


def delay_memories(segments, widths, *, columns=None):
    """The memories for ``segments``, a list of ``(value, start, end)`` (the value read in
    cycle ``start`` and next in ``end``, nothing between), ``widths`` value -> bits, with at
    most ``columns`` columns in all (None: as many as the least cost takes).

    Returns
    -------
    tuple of DelayMemory, in order of delay (a segment in none stays in registers)

    >>> [(m.delay, m.width) for m in delay_memories([("x", 0, 20), ("y", 1, 20)],
    ...                                             {"x": 8, "y": 8})]
    [(18, 16)]
    >>> delay_memories([("x", 0, 20), ("y", 1, 20)], {"x": 8, "y": 8}, columns=0)
    ()
    >>> delay_memories([("x", 0, 3)], {"x": 16})
    ()
    """
    usable = [s for s in segments if s[2] - s[1] - 1 >= MIN_DELAY]
    lengths = sorted({end - start for _, start, end in usable})
    by_length = {n: sorted((s for s in usable if s[2] - s[1] == n), key=lambda s: s[1:])
                 for n in lengths}
    count = len(lengths)
    # No choice takes more columns than one memory a length would: with that many, the
    # budget binds nowhere and the choice is the least cost's.
    most = sum(-(-sum(widths[v] for v, _, _ in by_length[n]) // COLUMN_BITS) for n in lengths)
    budget = most if columns is None else min(columns, most)
    # best[i][c]: the least cost of the lengths from i on with at most c columns, and its
    # choice: (False, i + 1) keeps length i in registers, (True, j) puts lengths i .. j - 1
    # in one memory.
    best = [[0] * (budget + 1) for _ in range(count + 1)]
    choice = [[None] * (budget + 1) for _ in range(count + 1)]
    for i in range(count - 1, -1, -1):
        group = by_length[lengths[i]]
        kept = sum(lengths[i] * widths[v] for v, _, _ in group)
        for c in range(budget + 1):
            best[i][c], choice[i][c] = kept + best[i + 1][c], (False, i + 1)
            width = pad = 0
            for j in range(i + 1, count + 1):
                for v, _, _ in by_length[lengths[j - 1]]:
                    width += widths[v]
                    pad += (lengths[j - 1] - lengths[i]) * widths[v]
                taken = -(-width // COLUMN_BITS)
                if taken > c:
                    break
                cost = COLUMN_COST * taken + pad + width + best[j][c - taken]
                if cost < best[i][c]:
                    best[i][c], choice[i][c] = cost, (True, j)
    memories, i, c = [], 0, budget
    while i < count:
        in_memory, j = choice[i][c]
        if in_memory:
            delay = lengths[i] - 1
            placed, offset = [], 0
            for n in lengths[i:j]:
                for value, start, end in by_length[n]:
                    placed.append(Segment(value, start, end, n - lengths[i], offset,
                                          widths[value]))
                    offset += widths[value]
            memories.append(DelayMemory(delay, 1 << (delay - 1).bit_length(), offset,
                                        tuple(placed)))
            c -= -(-offset // COLUMN_BITS)
        i = j
    return tuple(memories)
