"""The boards of ``tangent-unit board``: the Amaranth platform of each (from amaranth-boards),
which LED shows what, and the top module that puts :class:`~fpga.selftest.SelfTest` on it.
"""

from dataclasses import dataclass

from amaranth.hdl import Elaboratable, Module, Signal
from amaranth.lib import io
from tangent_unit.registry import Registry
from .targets import target as find_target

__all__ = ["Board", "BOARDS", "board", "led_pins", "BoardTop", "HEARTBEAT_HZ"]

#: The heartbeat LED blinks at this rate (on half the period, off half).
HEARTBEAT_HZ = 1


def _icebreaker():
    from amaranth_boards.icebreaker import ICEBreakerPlatform
    platform = ICEBreakerPlatform()
    # The snap-off section's LEDs (attached as the board ships; PMOD2 where snapped off).
    platform.add_resources(platform.break_off_pmod)
    return platform


def _ulx3s_25f():
    from amaranth_boards.ulx3s import ULX3S_25F_Platform
    return ULX3S_25F_Platform()


def _tangnano9k():
    from amaranth_boards.tang_nano_9k import TangNano9kPlatform
    # Amaranth 0.5's Gowin script calls nextpnr's old Gowin architecture; the family module
    # says how nextpnr-himbaechel takes it.
    from .families.gowin import himbaechel_platform
    return himbaechel_platform(TangNano9kPlatform)()


@dataclass(frozen=True)
class Board:
    """One board.

    Parameters
    ----------
    name : str
        What ``--board`` calls it.
    description : str
        The board and its FPGA in words.
    platform : callable
        Makes a fresh Amaranth platform (one build each).
    target : str
        The :data:`~fpga.targets.TARGETS` entry of its FPGA: the cell names and capacities
        the resources are counted by (the same die; the package differs).
    leds : dict, role -> (resource name, number)
        The LEDs of ``pass``, ``fail`` and ``heartbeat``.
    led_words : dict, role -> str
        Where a person finds each LED on the board.
    program : str
        The command that programs it (``{bitstream}`` is the file).
    """

    name: str
    description: str
    platform: object
    target: str
    leds: dict
    led_words: dict
    program: str

    @property
    def bitstream(self):
        """The extension of the file the board is programmed with (its FPGA family's)."""
        return find_target(self.target).fpga_family.bitstream

    @property
    def tools(self):
        """``{environment variable: YoWASP launcher}``: what Amaranth's build script runs
        (its ``YOSYS``, ``NEXTPNR_*``, ``*PACK``; its FPGA family's)."""
        return find_target(self.target).fpga_family.build_tools


BOARDS = Registry('board', {
    "icebreaker": Board(
        name="icebreaker", description="1BitSquared iCEBreaker (iCE40 UP5K-SG48, 12 MHz)",
        platform=_icebreaker, target="ice40-up5k",
        leds={"pass": ("led_g", 0), "fail": ("led_r", 0), "heartbeat": ("led_g", 1)},
        led_words={"pass": "the main board's green LED", "fail": "the main board's red LED",
                   "heartbeat": "the snap-off section's green LED on PMOD2 pin 1"},
        program="iceprog {bitstream}"),
    "ulx3s-25f": Board(
        name="ulx3s-25f", description="Radiona ULX3S (ECP5 LFE5U-25F-6BG381, 25 MHz)",
        platform=_ulx3s_25f, target="ecp5-25k",
        leds={"pass": ("led", 0), "fail": ("led", 1), "heartbeat": ("led", 7)},
        led_words={"pass": "LED D0", "fail": "LED D1", "heartbeat": "LED D7"},
        program="openFPGALoader -b ulx3s {bitstream}"),
    "tangnano9k": Board(
        name="tangnano9k", description="Sipeed Tang Nano 9K (Gowin GW1NR-LV9QN88PC6/I5, 27 MHz)",
        platform=_tangnano9k, target="gowin-gw1nr9",
        leds={"pass": ("led", 0), "fail": ("led", 1), "heartbeat": ("led", 5)},
        led_words={"pass": "LED 0 (the first of the six)", "fail": "LED 1",
                   "heartbeat": "LED 5 (the last)"},
        program="openFPGALoader -b tangnano9k {bitstream}"),
})


def board(name):
    """The :class:`Board` called ``name``.

    >>> board("icebreaker").target
    'ice40-up5k'
    """
    return BOARDS.lookup(name)


def led_pins(spec):
    """``{role: FPGA pin}`` of the board's LEDs, as its platform defines them."""
    platform = spec.platform()
    pins = {}
    for role, (name, number) in spec.leds.items():
        resource = platform.lookup(name, number)
        pins[role] = " ".join(resource.ios[0].map_names(platform._conn_pins, resource))
    return pins


class BoardTop(Elaboratable):
    """``selftest`` on the board ``spec``: its ``passed`` and ``failed`` on their LEDs and a
    heartbeat (the board's clock divided down to :data:`HEARTBEAT_HZ`) on a third.

    The platform's default clock drives the ``sync`` domain, with its power-on reset.
    """

    def __init__(self, selftest, spec):
        self.selftest = selftest
        self.spec = spec

    def elaborate(self, platform):
        m = Module()
        m.submodules.selftest = test = self.selftest
        leds = {}
        for role, (name, number) in self.spec.leds.items():
            m.submodules[f"{role}_led"] = leds[role] = io.Buffer(
                "o", platform.request(name, number, dir="-"))
        half = max(1, round(platform.default_clk_frequency / (2 * HEARTBEAT_HZ)))
        count = Signal(range(half))
        beat = Signal()
        with m.If(count == half - 1):
            m.d.sync += [count.eq(0), beat.eq(~beat)]
        with m.Else():
            m.d.sync += count.eq(count + 1)
        m.d.comb += [leds["pass"].o.eq(test.passed), leds["fail"].o.eq(test.failed),
                     leds["heartbeat"].o.eq(beat)]
        return m
