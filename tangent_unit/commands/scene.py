"""``tangent-unit scene``: render a scene (a built-in one or a glTF file, .glb or .gltf) the
classic way and through a configuration of the unit, with a tile through the RTL, and write
the pictures, the error heat map and DIR/scene.json."""

import sys
import warnings

from tangent_unit.models.files import check_output_folder
from tangent_unit.scenes import SCENES, SceneWarning, load_scene, write_scene
from tangent_unit.scenes.formats import files_text, path_metavar
from tangent_unit.scenes.recommend import RECOMMENDED, recommended_config
from tangent_unit.scenes.rtl_tile import rtl_defaults
from tangent_unit.scenes.skip import SKIP_PIXELS
from tangent_unit.sim.rtl_run import RTL_SIMULATORS, default_simulator, rtl_simulator
from ..cli import CommandError
from ._common import add_config_argument, config_from_args
from ._progress import add_quiet_argument, busy

__all__ = ["add_arguments", "run", "load_scene_telling", "MAX_SIZE"]

#: Pictures at most this many pixels wide and high (a frame keeps about 1 KB per pixel).
MAX_SIZE = 2048


def add_arguments(parser):
    parser.add_argument("--scene", required=True, metavar=f"NAME|{path_metavar()}",
                        help=f"a built-in scene ({', '.join(SCENES)}) or "
                             f"{files_text(versions=True)} with a normal map")
    add_config_argument(parser, default=None,
                        default_help=f"{RECOMMENDED}, the one the project recommends")
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="output directory (created if missing)")
    parser.add_argument("--size", type=int, default=512, metavar="PIXELS",
                        help=f"the picture's width and height (default: 512, at most "
                             f"{MAX_SIZE})")
    parser.add_argument("--rtl-sim", choices=tuple(RTL_SIMULATORS), default=None,
                        help="what runs the RTL, cycle by cycle: the exported Verilog under "
                             "Verilator (its build cached by the Verilog's digest) or the "
                             "Amaranth design under Amaranth's simulator, about a thousand "
                             "times slower (default: verilator where it is installed)")
    parser.add_argument("--rtl-tile", type=int, default=None, metavar="PIXELS",
                        help="the side of the square tile run through the RTL (default: under "
                             "Verilator the whole frame, --size; under Amaranth 64, about 7 s "
                             "on the barrel, or --size where that is smaller; 0: none)")
    parser.add_argument("--skip-pixels", type=int, default=None, metavar="PIXELS",
                        help=f"pixels of the frame, evenly spread, whose vectors run through "
                             f"the RTL with and without run-time skip for scene.json's skip "
                             f"figures (default: under Verilator every pixel; under Amaranth "
                             f"{SKIP_PIXELS}, about 4 s; 0: none)")
    add_quiet_argument(parser)


def load_scene_telling(name, command):
    """:func:`scenes.load_scene`, each :class:`scenes.SceneWarning` (tangents made here, and
    the like) told as one line ``tangent-unit COMMAND: warning: ...`` on stderr; other
    warnings go on as they were."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SceneWarning)
        scene = load_scene(name)
    for warning in caught:
        if issubclass(warning.category, SceneWarning):
            print(f"tangent-unit {command}: warning: {warning.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(warning.message, warning.category, warning.filename,
                                   warning.lineno)
    return scene


def _simulator(args):
    """The RTL's simulator: the one asked for, else Verilator where it is installed, else
    Amaranth's (told in one line when a tile or skip figures are to be run)."""
    if args.rtl_sim is not None:
        if not rtl_simulator(args.rtl_sim).available():
            raise CommandError(f"--rtl-sim {args.rtl_sim}: no `{args.rtl_sim}` program on the "
                               f"PATH; install it, or take --rtl-sim {default_simulator()}")
        return args.rtl_sim
    simulator = default_simulator()
    if not rtl_simulator(simulator).whole_frame and (args.rtl_tile != 0
                                                     or args.skip_pixels != 0):
        print("tangent-unit scene: note: Verilator is not installed; the RTL runs under "
              "Amaranth's simulator, a tile and a sample of the frame, not the whole frame",
              file=sys.stderr)
    return simulator


def run(args):
    if not 16 <= args.size <= MAX_SIZE:
        args._parser.error(f"--size must be between 16 and {MAX_SIZE}, not {args.size}")
    simulator = _simulator(args)
    tile, pixels = rtl_defaults(simulator, args.size)
    if args.rtl_tile is None:           # not given: the default, within the picture
        args.rtl_tile = tile
    if args.skip_pixels is None:
        args.skip_pixels = pixels
    if not 0 <= args.rtl_tile <= args.size:
        args._parser.error(f"--rtl-tile must be between 0 and --size ({args.size}), "
                           f"not {args.rtl_tile}")
    if not 0 <= args.skip_pixels <= args.size * args.size:
        args._parser.error(f"--skip-pixels must be between 0 and the picture's "
                           f"{args.size * args.size} pixels, not {args.skip_pixels}")
    check_output_folder(args.output)        # before the work, not after it
    scene = load_scene_telling(args.scene, "scene")
    config = recommended_config(scene) if args.config is None else config_from_args(args)
    with busy(args, f"rendering {scene.name}"):
        summary = write_scene(scene, config, args.output, size=args.size, tile=args.rtl_tile,
                              skip_pixels=args.skip_pixels, simulator=simulator)
    for warning in summary["warnings"]:
        print(f"tangent-unit scene: warning: {warning}", file=sys.stderr)
    psnr = summary["psnr_db"]
    print(f"{scene.name} through {config.name}: {summary['pixels']} pixels, "
          f"{'identical to' if psnr is None else f'PSNR {psnr:.2f} dB against'} the classic "
          f"path, worst {summary['worst_levels']} levels; frame "
          f"{summary['seconds']['frame']:.2f} s -> {args.output}")
    rtl = summary.get("rtl")
    if rtl is not None:
        side = rtl["tile"]["size"]
        where = "RTL, whole frame" if rtl["whole_frame"] else f"RTL tile {side}x{side}"
        print(f"{where} ({rtl['simulator']}): {rtl['vectors']} vectors, {rtl['cycles']} "
              f"cycles, {rtl['mismatches']} mismatches against the model "
              f"({summary['seconds']['rtl']:.2f} s)")
        if rtl["mismatches"]:
            raise CommandError(f"the RTL differs from the bit-exact model on "
                               f"{rtl['mismatches']} of {rtl['vectors']} vectors of the tile")
    skip = summary.get("skip")
    if skip is not None:
        change = ("the picture unchanged" if skip["image_unchanged"] else
                  f"the picture {skip['worst_levels_vs_without']} levels off")
        if skip["config"] is None:
            print(f"run-time skip: not available: {skip['why']}")
        elif not skip["available"]:
            print(f"run-time skip: {skip['frame_fraction']:.1%} of the frame's vectors could take "
                  f"the short path, {change}; {skip['why']}")
        else:
            print(f"run-time skip ({skip['config']}): {skip['fraction']:.1%} of "
                  f"{skip['vectors']} vectors took the short path, "
                  f"{skip['cycles_per_vector']:.3f} cycles a vector against "
                  f"{skip['cycles_per_vector_without_skip']:.3f} without "
                  f"({skip['speedup']:.3f}x), {change}")
            if not skip["bit_exact"]:
                raise CommandError("the RTL with run-time skip differs from the bit-exact "
                                   "model")
        if not skip["image_unchanged"]:
            raise CommandError(f"run-time skip changed the picture by up to "
                               f"{skip['worst_levels_vs_without']} levels")
    return 0
