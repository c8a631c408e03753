"""How the hardware computes it: the Amaranth unit, its schedules and the Verilog export."""

from .schedule import PRODUCTS, SCHEDULE_TABLE, Schedule, Slot, schedule_for
from .tangent_unit import TangentUnit, input_layout, output_layout
from .export import TangentUnitTop, export_files, port_table, write_export
from ._lint import find_tool

__all__ = ["TangentUnit", "input_layout", "output_layout",
           "PRODUCTS", "SCHEDULE_TABLE", "Schedule", "Slot", "schedule_for",
           "TangentUnitTop", "export_files", "port_table", "write_export", "find_tool"]
# rtl.schedule_doc (the docs/schedule.md renderer) is run as `python -m tangent_unit.rtl.schedule_doc`.
