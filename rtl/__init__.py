"""How the hardware computes it: the Amaranth unit, its schedules and the Verilog export."""

from tangent_unit._lazy import lazy_exports

__all__ = ["TangentUnit", "input_layout", "output_layout",
           "PRODUCTS", "SCHEDULE_TABLE", "Schedule", "Slot", "schedule_for",
           "TangentUnitTop", "export_files", "port_table", "write_export", "find_tool"]

# Each name from its module, imported on first use (importing one module imports no other).
lazy_exports(__name__, {
    ".schedule": ("PRODUCTS", "SCHEDULE_TABLE", "Schedule", "Slot", "schedule_for"),
    ".tangent_unit": ("TangentUnit", "input_layout", "output_layout"),
    ".export": ("TangentUnitTop", "export_files", "port_table", "write_export"),
    "._lint": ("find_tool",),
})
# docs/schedule.md is rendered by docs/generators/schedule.py (`python -m docs.generators.schedule`).
