"""The FPGA flow: the unit synthesized, placed and routed on real devices with the YoWASP
tools, in an out-of-context harness, beside the ceilings of the same flow.

It sits above :mod:`rtl` and :mod:`models` and uses them only through their public API (the
Verilog export, the configuration); only the command line (and a benchmark) import it.
"""

from ._tools import ToolError, TOOL_TIMEOUT_S
from .cache import CACHE_ENV, default_cache_dir
from .flow import (FLOW_VERSION, MAX_SEED, RESULT_KEYS, check_seed, ceiling_shape, synthesize,
                   tool_versions)
from .harness import MulShape, Port, harness_verilog, multiplier_verilog, rom_verilog
from .targets import RESOURCES, TARGETS, Target, target

__all__ = ["synthesize", "RESULT_KEYS", "FLOW_VERSION", "MAX_SEED", "check_seed",
           "ceiling_shape", "tool_versions",
           "ToolError", "TOOL_TIMEOUT_S", "CACHE_ENV", "default_cache_dir",
           "Target", "TARGETS", "RESOURCES", "target",
           "Port", "MulShape", "harness_verilog", "multiplier_verilog", "rom_verilog"]
