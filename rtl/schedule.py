"""The schedules of the RTL: the data live in :mod:`models.schedules` (a configuration is
checked against them when it is made); this module is their place in the RTL's namespace."""

from tangent_unit.models.schedules import (PRODUCTS, SCHEDULE_TABLE, Schedule, Slot, asap_schedule,
                                           schedule_for)

__all__ = ["PRODUCTS", "Slot", "Schedule", "SCHEDULE_TABLE", "schedule_for",
           "asap_schedule"]
