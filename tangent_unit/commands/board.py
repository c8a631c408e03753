"""``tangent-unit board``: a self-testing bitstream of the unit for a real board, through
Amaranth's platform flow (amaranth-boards) and the YoWASP tools."""

from tangent_unit.fpga import (BOARDS, DEFAULT_VECTORS, MAX_VECTORS, ToolError, board, board_config,
                               build_board, check_seed)
from tangent_unit.fpga.boards import led_pins
from tangent_unit.fpga.targets import target
from tangent_unit.models.config import TIMINGS
from ..cli import CommandError
from ._common import add_config_argument, config_from_args, print_json

__all__ = ["add_arguments", "run", "format_result"]


def add_arguments(parser):
    add_config_argument(parser)
    parser.add_argument("--board", required=True, metavar="|".join(BOARDS),
                        help="the board: " + ", ".join(f"{n} ({b.description})"
                                                      for n, b in BOARDS.items()))
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="output directory (created if missing)")
    parser.add_argument("--timing", choices=TIMINGS, default="closed",
                        help="the unit's timing: closed (default: a register after every "
                             "step and each multiplier in its DSP block's registers, the form "
                             "that runs near the DSP ceiling) or drawn (the schedule as drawn)")
    parser.add_argument("--vectors", type=int, default=DEFAULT_VECTORS,
                        help=f"vectors of one self-test run (default: {DEFAULT_VECTORS})")
    parser.add_argument("--seed", type=int, default=1,
                        help="nextpnr's placement seed (default: 1)")
    parser.add_argument("--no-dsp", action="store_true",
                        help="synthesize as Amaranth's iCE40 flow does by default, without "
                             "synth_ice40 -dsp (every multiplier in logic; on ECP5 "
                             "synth_ecp5 -nodsp): to measure what the DSPs save")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--no-cache", action="store_true",
                        help="run the tools even where a result is cached (the fresh result "
                             "replaces it); the cache is $TANGENT_UNIT_CACHE or "
                             "~/.cache/tangent-unit/synth")


def format_result(result):
    """The short human summary of a :func:`fpga.build_board` result."""
    spec = board(result["board"])
    cells = target(spec.target)
    names = {r: cells.cell_name(r) for r in ("dsp", "lut", "carry", "ff", "bram")}
    resources = ", ".join(f"{result[r]} {names[r]}" for r in names)
    placed = ", ".join(f"{u['used']}/{u['available']} {cells.placed[r]}"
                       for r, u in result["placed"].items() if r != "ff")
    pins = led_pins(spec)
    leds = "; ".join(f"{role.upper() if role != 'heartbeat' else role}: "
                     f"{spec.led_words[role]} (FPGA pin {pins[role]})" for role in spec.leds)
    registered, total = result["dsp_registered_count"]
    lines = [
        f"{result['config']} on {result['board']} ({result['device']}), seed "
        f"{result['seed']}",
        f"  bitstream      {result['bitstream']} (program: "
        f"{spec.program.format(bitstream=result['bitstream'])})",
        f"  self-test      {result['vectors']} vectors a run, again and again, expected "
        f"CRC-32 {result['expected_crc']}",
        f"  LEDs           {leds}",
        f"  resources      {resources} (Yosys, the whole design); placed {placed}",
        f"  fmax           {result['fmax_mhz']:.2f} MHz (the board's clock: "
        f"{result['clock_mhz']:g} MHz)",
        f"  critical path  {result['critical_path']}",
        f"  DSP registers  {registered} of {total} DSP blocks use their input and output "
        f"registers",
        "  tools          " + ", ".join(f"{k} {v}" for k, v in result["tools"].items()),
    ]
    return "\n".join(lines) + "\n"


def run(args):
    config = board_config(config_from_args(args), timing=args.timing)
    try:
        board(args.board)
        check_seed(args.seed)
    except ValueError as error:
        args._parser.error(str(error))
    if not 1 <= args.vectors <= MAX_VECTORS:
        args._parser.error(f"argument --vectors: must be between 1 and {MAX_VECTORS}, "
                           f"not {args.vectors}")
    try:
        result = build_board(config, args.board, out_dir=args.output, vectors=args.vectors,
                             seed=args.seed, dsp=not args.no_dsp, cache=not args.no_cache)
    except ToolError as error:
        raise CommandError(str(error)) from None
    if args.json:
        print_json(result)
    else:
        print(format_result(result), end="")
    return 0
