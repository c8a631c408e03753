"""The FPGA flow: the unit synthesized, placed and routed on real devices with the YoWASP
tools, in an out-of-context harness, beside the ceilings of the same flow; and the unit as a
self-testing bitstream for real boards, through Amaranth's own platform flow.

It sits above :mod:`rtl` and :mod:`models` and uses them only through their public API (the
Verilog export, the unit component, the model, the configuration), and :mod:`sim`'s stream
bench for the gate-level check of a synthesized netlist (:mod:`fpga.netlist`); only the
command line (and a benchmark) import it.
"""

from ._tools import ToolError, TOOL_TIMEOUT_S
from .cache import CACHE_ENV, default_cache_dir
from .flow import (FLOW_VERSION, MAX_SEED, RESULT_KEYS, check_seed, ceiling_shape, synthesize,
                   tool_versions)
from .harness import MulShape, Port, harness_verilog, multiplier_verilog, rom_verilog
from .targets import RESOURCES, TARGETS, Target, target
from .boards import BOARDS, Board, BoardTop, board
from .bitstream import DEFAULT_VECTORS, DoesNotFit, board_config, build_board, check_clock
from .selftest import MAX_VECTORS, SelfTest

__all__ = ["synthesize", "RESULT_KEYS", "FLOW_VERSION", "MAX_SEED", "check_seed",
           "ceiling_shape", "tool_versions",
           "ToolError", "TOOL_TIMEOUT_S", "CACHE_ENV", "default_cache_dir",
           "Target", "TARGETS", "RESOURCES", "target",
           "Port", "MulShape", "harness_verilog", "multiplier_verilog", "rom_verilog",
           "build_board", "board_config", "check_clock", "DoesNotFit", "DEFAULT_VECTORS",
           "BOARDS", "Board", "BoardTop", "board", "SelfTest", "MAX_VECTORS"]
